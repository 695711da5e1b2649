// libFuzzer target: the Gear 360 chunk demuxer on arbitrary bytes and transfer splits. It must
// never crash, never hold more than it may, and account for every byte it was given.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "drivers/gear360/chunk_demuxer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  // The first byte chooses the split size, so the fuzzer explores transfer boundaries too.
  const size_t split = size_t(data[0] % 64) + 1;
  ++data;
  --size;
  constexpr size_t kMaxPayload = 4096;
  rig::drivers::ChunkDemuxer demuxer(kMaxPayload);
  std::vector<rig::drivers::StreamChunk> out;
  size_t consumedByChunks = 0;
  for (size_t position = 0; position < size; position += split) {
    const size_t n = size - position < split ? size - position : split;
    out.clear();
    demuxer.feed(data + position, n, out);
    for (const auto& chunk : out) {
      if (chunk.data.size() > kMaxPayload) std::abort();
      consumedByChunks += rig::drivers::ChunkDemuxer::kHeaderSize + chunk.data.size() +
                          (chunk.prefix ? rig::drivers::ChunkDemuxer::kVideoPrefixSize : 0);
    }
    if (demuxer.buffered() > rig::drivers::ChunkDemuxer::kHeaderSize + kMaxPayload + split) {
      std::abort();
    }
  }
  const auto& stats = demuxer.stats();
  // Every byte is in a chunk, discarded, skipped as malformed, or still buffered.
  if (consumedByChunks + stats.discardedBytes + demuxer.buffered() > size) std::abort();
  return 0;
}
