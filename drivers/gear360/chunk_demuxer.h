// The incremental demuxer of the Gear 360 stream endpoint: tagged chunks ("00VD" video,
// "00AU" audio, big-endian u32 size, payload) split across transfers, with resync after
// garbage and a bounded buffer. Pure logic; protocol facts are in drivers/gear360/protocol.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace rig::drivers {

struct StreamChunk {
  enum class Kind { Video, Audio };
  Kind kind = Kind::Video;
  // Video: the HEVC bytes after the 8-byte prefix; audio: the whole payload.
  std::vector<uint8_t> data;
  // Video: the 8-byte prefix read as a little-endian u64 (believed to be a timestamp; its
  // unit is unverified, so it is passed on raw).
  std::optional<uint64_t> prefix;
};

struct DemuxerStats {
  uint64_t chunks = 0;
  uint64_t discardedBytes = 0;  // bytes skipped while looking for a tag
  uint64_t resyncs = 0;         // times the stream was found out of step
  uint64_t oversized = 0;       // headers claiming more than maxPayload (treated as garbage)
  uint64_t malformed = 0;       // video chunks shorter than their 8-byte prefix
};

class ChunkDemuxer {
 public:
  static constexpr size_t kHeaderSize = 8;  // tag + size
  static constexpr size_t kVideoPrefixSize = 8;

  // maxPayload bounds every buffer: a chunk may not be larger (a 2560x1280 HEVC key frame is
  // a few hundred KiB; 8 MiB leaves room).
  explicit ChunkDemuxer(size_t maxPayload = 8 << 20) : maxPayload_(maxPayload) {}

  // Appends one transfer's bytes and moves every complete chunk to `out`.
  void feed(const uint8_t* data, size_t size, std::vector<StreamChunk>& out);
  // Forgets a partial chunk (after the stream restarts).
  void reset();

  const DemuxerStats& stats() const { return stats_; }
  // Bytes held waiting for the rest of a chunk; never more than kHeaderSize + maxPayload plus
  // the last transfer fed.
  size_t buffered() const { return buffer_.size() - start_; }

 private:
  // Drops bytes up to the next possible tag; keeps a tail that could be a tag's beginning.
  void resync();

  size_t maxPayload_;
  std::vector<uint8_t> buffer_;
  size_t start_ = 0;  // parse position in buffer_
  bool inSync_ = true;
  DemuxerStats stats_;
};

}  // namespace rig::drivers
