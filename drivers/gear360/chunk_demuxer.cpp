// ChunkDemuxer: parse what is complete, resync on anything that is not a chunk header.
#include "drivers/gear360/chunk_demuxer.h"

#include <algorithm>
#include <cstring>

namespace rig::drivers {
namespace {

constexpr uint8_t kVideoTag[4] = {'0', '0', 'V', 'D'};
constexpr uint8_t kAudioTag[4] = {'0', '0', 'A', 'U'};

bool isTag(const uint8_t* p) {
  return std::memcmp(p, kVideoTag, 4) == 0 || std::memcmp(p, kAudioTag, 4) == 0;
}

uint32_t readBigEndian32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}

uint64_t readLittleEndian64(const uint8_t* p) {
  uint64_t value = 0;
  for (int i = 7; i >= 0; --i) value = (value << 8) | p[i];
  return value;
}

}  // namespace

void ChunkDemuxer::reset() {
  buffer_.clear();
  start_ = 0;
  inSync_ = true;
}

void ChunkDemuxer::resync() {
  const size_t end = buffer_.size();
  size_t position = start_ + 1;
  // Look for a whole tag; failing that keep up to 3 trailing bytes that may begin one.
  while (position + 4 <= end && !isTag(&buffer_[position])) ++position;
  if (position + 4 > end) position = std::max(start_ + 1, end >= 3 ? end - 3 : 0);
  stats_.discardedBytes += position - start_;
  start_ = position;
}

void ChunkDemuxer::feed(const uint8_t* data, size_t size, std::vector<StreamChunk>& out) {
  buffer_.insert(buffer_.end(), data, data + size);
  for (;;) {
    const size_t available = buffer_.size() - start_;
    if (available < 4) break;
    const uint8_t* header = &buffer_[start_];
    if (!isTag(header)) {
      if (inSync_) ++stats_.resyncs;
      inSync_ = false;
      const size_t before = start_;
      resync();
      if (start_ == before) break;
      continue;
    }
    if (available < kHeaderSize) break;
    const uint32_t payloadSize = readBigEndian32(header + 4);
    if (payloadSize > maxPayload_) {
      // A tag-like pattern in garbage, or a corrupt size: either way not a chunk we can hold.
      ++stats_.oversized;
      if (inSync_) ++stats_.resyncs;
      inSync_ = false;
      resync();
      continue;
    }
    if (available < kHeaderSize + payloadSize) break;
    const bool video = std::memcmp(header, kVideoTag, 4) == 0;
    const uint8_t* payload = header + kHeaderSize;
    inSync_ = true;
    start_ += kHeaderSize + payloadSize;
    if (video && payloadSize < kVideoPrefixSize) {
      ++stats_.malformed;
      continue;
    }
    StreamChunk chunk;
    chunk.kind = video ? StreamChunk::Kind::Video : StreamChunk::Kind::Audio;
    if (video) {
      chunk.prefix = readLittleEndian64(payload);
      chunk.data.assign(payload + kVideoPrefixSize, payload + payloadSize);
    } else {
      chunk.data.assign(payload, payload + payloadSize);
    }
    ++stats_.chunks;
    out.push_back(std::move(chunk));
  }
  // Compact, so the buffer holds only the unparsed tail.
  if (start_ > 0) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
}

}  // namespace rig::drivers
