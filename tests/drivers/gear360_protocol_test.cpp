// The Gear 360 chunk demuxer on random splits and garbage, and the protocol framing.
#include <gtest/gtest.h>

#include <cerrno>
#include <random>

#include "drivers/gear360/chunk_demuxer.h"
#include "drivers/gear360/protocol.h"

namespace rig::drivers {
namespace {

struct Expected {
  StreamChunk::Kind kind;
  std::vector<uint8_t> data;
  uint64_t prefix;
};

void appendChunk(std::vector<uint8_t>& stream, const Expected& chunk) {
  const bool video = chunk.kind == StreamChunk::Kind::Video;
  const char* tag = video ? "00VD" : "00AU";
  stream.insert(stream.end(), tag, tag + 4);
  const uint32_t size = static_cast<uint32_t>(chunk.data.size() + (video ? 8 : 0));
  for (int shift = 24; shift >= 0; shift -= 8) stream.push_back(uint8_t(size >> shift));
  if (video) {
    for (int i = 0; i < 8; ++i) stream.push_back(uint8_t(chunk.prefix >> (8 * i)));
  }
  stream.insert(stream.end(), chunk.data.begin(), chunk.data.end());
}

// Random bytes without '0', so garbage never holds a tag by chance.
std::vector<uint8_t> garbage(std::mt19937& random, size_t size) {
  std::vector<uint8_t> bytes(size);
  for (auto& b : bytes) {
    do {
      b = uint8_t(random());
    } while (b == '0');
  }
  return bytes;
}

void feedInRandomSplits(ChunkDemuxer& demuxer, const std::vector<uint8_t>& stream,
                        std::mt19937& random, size_t maxSplit, std::vector<StreamChunk>& out) {
  size_t position = 0;
  while (position < stream.size()) {
    const size_t n = std::min(stream.size() - position, size_t(random() % maxSplit) + 1);
    demuxer.feed(stream.data() + position, n, out);
    position += n;
  }
}

void expectSame(const std::vector<StreamChunk>& got, const std::vector<Expected>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].kind, expected[i].kind) << i;
    EXPECT_EQ(got[i].data, expected[i].data) << i;
    if (expected[i].kind == StreamChunk::Kind::Video) {
      ASSERT_TRUE(got[i].prefix.has_value());
      EXPECT_EQ(*got[i].prefix, expected[i].prefix) << i;
    } else {
      EXPECT_FALSE(got[i].prefix.has_value());
    }
  }
}

TEST(ChunkDemuxer, RandomSplitsGiveBackEveryChunk) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 random(seed);
    std::vector<Expected> chunks;
    std::vector<uint8_t> stream;
    for (int i = 0; i < 60; ++i) {
      Expected chunk;
      chunk.kind = random() % 3 ? StreamChunk::Kind::Video : StreamChunk::Kind::Audio;
      chunk.data.resize(random() % 3000);
      for (auto& b : chunk.data) b = uint8_t(random());  // may contain tags: must not matter
      chunk.prefix = (uint64_t(random()) << 32) | random();
      chunks.push_back(chunk);
      appendChunk(stream, chunk);
    }
    ChunkDemuxer demuxer;
    std::vector<StreamChunk> out;
    feedInRandomSplits(demuxer, stream, random, seed % 2 ? 7 : 4000, out);
    expectSame(out, chunks);
    EXPECT_EQ(demuxer.stats().discardedBytes, 0u);
    EXPECT_EQ(demuxer.stats().resyncs, 0u);
    EXPECT_EQ(demuxer.buffered(), 0u);
  }
}

TEST(ChunkDemuxer, ResyncsAfterGarbageAndDiscardsExactlyIt) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 random(seed);
    std::vector<Expected> chunks;
    std::vector<uint8_t> stream = garbage(random, random() % 50);  // joined mid-stream
    size_t garbageBytes = stream.size();
    size_t bursts = stream.empty() ? 0 : 1;
    for (int i = 0; i < 40; ++i) {
      Expected chunk;
      chunk.kind = random() % 2 ? StreamChunk::Kind::Video : StreamChunk::Kind::Audio;
      chunk.data = garbage(random, random() % 2000);
      chunk.prefix = random();
      chunks.push_back(chunk);
      appendChunk(stream, chunk);
      if (random() % 4 == 0) {
        const auto junk = garbage(random, 1 + random() % 300);
        stream.insert(stream.end(), junk.begin(), junk.end());
        garbageBytes += junk.size();
        ++bursts;
      }
    }
    // End on a chunk so trailing garbage is not left buffered.
    Expected last{StreamChunk::Kind::Audio, {1, 2, 3}, 0};
    chunks.push_back(last);
    appendChunk(stream, last);
    ChunkDemuxer demuxer;
    std::vector<StreamChunk> out;
    feedInRandomSplits(demuxer, stream, random, 1 + seed * 37, out);
    expectSame(out, chunks);
    EXPECT_EQ(demuxer.stats().discardedBytes, garbageBytes);
    EXPECT_EQ(demuxer.stats().resyncs, bursts);
  }
}

TEST(ChunkDemuxer, OversizedHeadersAreGarbageAndTheBufferStaysBounded) {
  ChunkDemuxer demuxer(1000);
  std::vector<uint8_t> stream = {'0', '0', 'V', 'D', 0x7f, 0xff, 0xff, 0xff, 'x', 'y'};
  Expected chunk{StreamChunk::Kind::Video, std::vector<uint8_t>(500, 7), 42};
  appendChunk(stream, chunk);
  std::vector<StreamChunk> out;
  demuxer.feed(stream.data(), stream.size(), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].data, chunk.data);
  EXPECT_EQ(demuxer.stats().oversized, 1u);
  EXPECT_EQ(demuxer.stats().discardedBytes, 10u);
  // An endless run of bytes that are not a chunk never grows the buffer past a tag's prefix.
  std::mt19937 random(3);
  for (int i = 0; i < 100; ++i) {
    const auto junk = garbage(random, 1000);
    demuxer.feed(junk.data(), junk.size(), out);
    EXPECT_LE(demuxer.buffered(), 3u);
  }
  // A video chunk too short for its prefix is counted and skipped.
  const std::vector<uint8_t> shortVideo = {'0', '0', 'V', 'D', 0, 0, 0, 3, 1, 2, 3};
  demuxer.feed(shortVideo.data(), shortVideo.size(), out);
  EXPECT_EQ(demuxer.stats().malformed, 1u);
  EXPECT_EQ(out.size(), 1u);
}

TEST(ChunkDemuxer, PartialChunkWaitsAndResetDropsIt) {
  ChunkDemuxer demuxer;
  std::vector<uint8_t> stream;
  appendChunk(stream, {StreamChunk::Kind::Audio, std::vector<uint8_t>(100, 1), 0});
  std::vector<StreamChunk> out;
  demuxer.feed(stream.data(), 50, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(demuxer.buffered(), 50u);
  demuxer.reset();
  EXPECT_EQ(demuxer.buffered(), 0u);
  demuxer.feed(stream.data(), stream.size(), out);
  EXPECT_EQ(out.size(), 1u);
}

TEST(Gear360Protocol, PtpCommandsAreLittleEndianContainers) {
  const auto bytes = gear360::encodePtpCommand(gear360::kGetDevicePropDesc, 1, {0xD407});
  const std::vector<uint8_t> expected = {16, 0, 0, 0, 1,    0,    0x14, 0x10,
                                         1,  0, 0, 0, 0x07, 0xD4, 0,    0};
  EXPECT_EQ(bytes, expected);
  gear360::PtpContainer container;
  ASSERT_EQ(gear360::decodePtpContainer(bytes.data(), bytes.size(), container), 0);
  EXPECT_EQ(container.code, gear360::kGetDevicePropDesc);
  EXPECT_EQ(container.payload.size(), 4u);
  EXPECT_EQ(gear360::decodePtpContainer(bytes.data(), bytes.size() - 1, container), -EBADMSG);
  const auto steps = gear360::modeSwitchSequence();
  ASSERT_EQ(steps.size(), 5u);
  std::vector<uint32_t> ids;
  for (const auto& step : steps) ids.push_back(step.transactionId);
  EXPECT_EQ(ids, (std::vector<uint32_t>{1, 0, 1, 2, 3}));
  EXPECT_EQ(steps[1].parameters, std::vector<uint32_t>{1});
}

TEST(Gear360Protocol, CommandAndReplyFraming) {
  const auto frame = gear360::frameCommand("CCTRL STREAM START");
  ASSERT_EQ(frame.size(), 18u + 5u);
  EXPECT_EQ(frame[0], 0x01);
  EXPECT_EQ(frame[1], 0x00);
  EXPECT_EQ(frame[2], 18);
  EXPECT_EQ(frame[3], 0x02);
  EXPECT_EQ(frame.back(), 0x03);
  std::string text;
  ASSERT_EQ(gear360::parseCommand(frame.data(), frame.size(), text), 0);
  EXPECT_EQ(text, "CCTRL STREAM START");
  EXPECT_TRUE(gear360::frameCommand("STREAM START").empty()) << "must start with CCTRL";
  EXPECT_TRUE(gear360::frameCommand("CCTRL " + std::string(300, 'x')).empty());
  const auto reply = gear360::frameReply("OK");
  ASSERT_EQ(gear360::parseReply(reply.data(), reply.size(), text), 0);
  EXPECT_EQ(text, "OK");
  const std::vector<uint8_t> noEtx = {1, 0, 2, 0, 2, 'O', 'K'};
  EXPECT_EQ(gear360::parseReply(noEtx.data(), noEtx.size(), text), -EBADMSG);
  EXPECT_EQ(gear360::streamQualityCommand(1), "CCTRL SET STATUS STREAM QUALITY PROFILE 1");
}

}  // namespace
}  // namespace rig::drivers
