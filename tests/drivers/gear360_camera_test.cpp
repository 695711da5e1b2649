// The Gear 360 driver against the simulated camera on the fake USB bus: mode switch, command
// channel, streaming through the demuxer, protocol errors, unplug and replug.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>

#include "drivers/fake/fake_clock.h"
#include "drivers/fake/fake_usb_bus.h"
#include "drivers/fake/simulated_gear360.h"
#include "drivers/gear360/gear360_camera.h"
#include "drivers/gear360/protocol.h"
#include "drivers/log.h"

namespace rig::drivers {
namespace {

class CapturedLog {
 public:
  CapturedLog()
      : previous_(setLogSink([this](LogLevel level, const std::string& m) {
          if (level != LogLevel::Info) messages.push_back(m);
        })) {}
  ~CapturedLog() { setLogSink(previous_); }
  bool contains(const std::string& text) const {
    for (const auto& m : messages) {
      if (m.find(text) != std::string::npos) return true;
    }
    return false;
  }
  std::vector<std::string> messages;

 private:
  LogSink previous_;
};

class Gear360Test : public ::testing::Test {
 protected:
  std::shared_ptr<SimulatedGear360> plugCamera(SimulatedGear360Config config = {}) {
    auto camera = std::make_shared<SimulatedGear360>(bus, clock, config);
    bus.plug(camera);
    return camera;
  }
  void SetUp() override { ASSERT_EQ(bus.open(), 0); }

  FakeClock clock;
  FakeUsbBus bus;
  CapturedLog log;
};

TEST_F(Gear360Test, SwitchesModeConfiguresAndStreamsChunkedVideo) {
  SimulatedGear360Config config;
  config.leadingGarbage = 1000;
  auto simulated = plugCamera(config);
  EXPECT_EQ(bus.devices(gear360::kVendorId, gear360::kMtpProductId).size(), 1u);
  Gear360Camera camera(bus, {"1-1.2", "", 0, 2000, 10000, 1000}, nullptr, clock);
  EXPECT_TRUE(simulated->ptpOperations().empty()) << "the constructor must not talk to it";
  ASSERT_EQ(camera.open(), 0) << (log.messages.empty() ? "" : log.messages.back());
  EXPECT_TRUE(simulated->inVr360Mode());
  EXPECT_EQ(simulated->ptpOperations(),
            (std::vector<uint16_t>{gear360::kCloseSession, gear360::kOpenSession,
                                   gear360::kGetDevicePropDesc, gear360::kGetObjectInfo}));
  EXPECT_EQ(camera.identity().serial, "R210SIM0001");
  EXPECT_EQ(camera.identity().busPath, "1-1.2");
  ASSERT_EQ(camera.modes().size(), 3u);
  ASSERT_EQ(camera.configure({FrameEncoding::Hevc, 1920, 960, 30}), 0);
  ASSERT_EQ(camera.start(), 0);
  EXPECT_EQ(simulated->commands(),
            (std::vector<std::string>{"CCTRL SET STATUS STREAM QUALITY PROFILE 1",
                                      "CCTRL SET STATUS LENS MODE 0", "CCTRL STREAM START"}));
  Frame frame;
  for (uint64_t k = 0; k < 12; ++k) {
    ASSERT_EQ(camera.nextFrame(frame, 500), 0) << k;
    EXPECT_EQ(frame.sequence, k);
    EXPECT_EQ(frame.encoding, FrameEncoding::Hevc);
    EXPECT_EQ(frame.encoded.size(), 3000u + (k % 7) * 100) << k;
    ASSERT_TRUE(frame.deviceTimestampNs.has_value());
    EXPECT_EQ(*frame.deviceTimestampNs, int64_t(k) * 33333000);
    EXPECT_TRUE(frame.image.empty()) << "no decoder given";
  }
  EXPECT_EQ(camera.demuxerStats().discardedBytes, 1000u);
  EXPECT_TRUE(log.messages.empty()) << log.messages.front();
  std::string reply;
  ASSERT_EQ(camera.command(gear360::kOpticalMetadataCommand, reply), 0);
  EXPECT_FALSE(reply.empty());
}

TEST_F(Gear360Test, TheModeSwitchIsSeenAsLeaveThenArriveOnTheSamePort) {
  std::vector<std::string> seen;
  const int handle = bus.addHotplug(gear360::kVendorId, 0, [&](const UsbDeviceInfo& d, bool in) {
    char text[64];
    std::snprintf(text, sizeof text, "%s %04x %s", in ? "arrived" : "left", d.productId,
                  d.portPath.c_str());
    seen.push_back(text);
  });
  ASSERT_GE(handle, 0);
  plugCamera();
  Gear360Camera camera(bus, {}, nullptr, clock);
  ASSERT_EQ(camera.open(), 0);
  EXPECT_EQ(seen, (std::vector<std::string>{"arrived 6860 1-1.2", "left 6860 1-1.2",
                                            "arrived a50c 1-1.2"}));
  bus.removeHotplug(handle);
  bus.unplug("1-1.2");
  EXPECT_EQ(seen.size(), 3u) << "no callback after removeHotplug";
}

TEST_F(Gear360Test, AlreadyInVr360ModeSkipsTheSwitch) {
  SimulatedGear360Config config;
  config.startInVr360 = true;
  auto simulated = plugCamera(config);
  Gear360Camera camera(bus, {"", "R210SIM0001", 0, 2000, 10000, 1000}, nullptr, clock);
  ASSERT_EQ(camera.open(), 0);
  EXPECT_TRUE(simulated->ptpOperations().empty());
  EXPECT_EQ(camera.configure({FrameEncoding::Hevc, 640, 320, 30}), -EINVAL);
}

TEST_F(Gear360Test, ARefusedModeSwitchIsALoggedProtocolError) {
  SimulatedGear360Config config;
  config.refuseModeSwitch = true;
  plugCamera(config);
  Gear360Camera camera(bus, {}, nullptr, clock);
  EXPECT_EQ(camera.open(), -EPROTO);
  EXPECT_TRUE(log.contains("GetDevicePropDesc(0xD407) answered 0x2005")) << log.messages.at(0);
}

TEST_F(Gear360Test, ACommandWithoutReplyTimesOutWithAMessage) {
  SimulatedGear360Config config;
  config.startInVr360 = true;
  config.silentCommands = true;
  plugCamera(config);
  Gear360Camera camera(bus, {}, nullptr, clock);
  ASSERT_EQ(camera.open(), 0);
  const int64_t before = clock.nowNs();
  EXPECT_EQ(camera.configure({FrameEncoding::Hevc, 2560, 1280, 15}), -ETIMEDOUT);
  EXPECT_EQ(clock.nowNs() - before, 2000000000);
  EXPECT_TRUE(log.contains("no reply to \"CCTRL SET STATUS STREAM QUALITY PROFILE 0\""));
}

TEST_F(Gear360Test, NoCameraAttachedIsENODEV) {
  Gear360Camera camera(bus, {}, nullptr, clock);
  EXPECT_EQ(camera.open(), -ENODEV);
}

TEST_F(Gear360Test, UnplugMidStreamIsACleanErrorAndReplugRecovers) {
  SimulatedGear360Config config;
  config.unplugAtVideoChunk = 5;
  auto simulated = plugCamera(config);
  Gear360Camera camera(bus, {"1-1.2", "", 0, 2000, 10000, 1000}, nullptr, clock);
  ASSERT_EQ(camera.open(), 0);
  ASSERT_EQ(camera.configure({FrameEncoding::Hevc, 1920, 960, 15}), 0);
  ASSERT_EQ(camera.start(), 0);
  Frame frame;
  int delivered = 0;
  int status = 0;
  while ((status = camera.nextFrame(frame, 500)) == 0) ++delivered;
  EXPECT_EQ(status, -ENODEV);
  EXPECT_LE(delivered, 5);
  EXPECT_GE(delivered, 4) << "the chunk in flight may be lost, no more";
  EXPECT_EQ(camera.nextFrame(frame, 500), -ENODEV);
  CameraEvent event;
  ASSERT_TRUE(camera.pollEvent(event));
  EXPECT_EQ(event.kind, CameraEvent::Kind::Unplugged);
  EXPECT_TRUE(log.contains("1-1.2"));
  camera.close();
  EXPECT_EQ(camera.open(), -ENODEV);
  simulated->replug();
  ASSERT_EQ(camera.open(), 0) << "the mode switch runs again";
  ASSERT_TRUE(camera.pollEvent(event));
  EXPECT_EQ(event.kind, CameraEvent::Kind::Replugged);
  ASSERT_EQ(camera.configure({FrameEncoding::Hevc, 1920, 960, 15}), 0);
  ASSERT_EQ(camera.start(), 0);
  ASSERT_EQ(camera.nextFrame(frame, 500), 0);
  EXPECT_EQ(*frame.deviceTimestampNs, 0) << "a fresh stream";
}

}  // namespace
}  // namespace rig::drivers

// The HEVC path end to end: a clip encoded now, streamed by the simulated camera, demuxed and
// decoded by the driver.
#include "drivers/gear360/hevc_decoder.h"
#include "tests/drivers/hevc_test_clip.h"

namespace rig::drivers {
namespace {

TEST_F(Gear360Test, DecodesTheHevcStreamToPictures) {
  constexpr int kFrames = 10, kWidth = 128, kHeight = 64;
  SimulatedGear360Config config;
  config.videoPackets = testing::encodeHevcClip(kFrames, kWidth, kHeight);
  if (config.videoPackets.size() != size_t(kFrames)) {
    GTEST_SKIP() << "no libx265 encoder in this libavcodec to make the test clip";
  }
  config.maxTransfer = 700;  // access units split over many transfers
  plugCamera(config);
  int error = 0;
  std::string chosen;
  auto decoder = makeHevcDecoder(error, &chosen);
  ASSERT_TRUE(decoder) << error;
  Gear360Camera camera(bus, {}, std::move(decoder), clock);
  ASSERT_EQ(camera.open(), 0);
  ASSERT_EQ(camera.configure({FrameEncoding::Hevc, 1920, 960, 30}), 0);
  ASSERT_EQ(camera.start(), 0);
  for (int k = 0; k < kFrames; ++k) {
    Frame frame;
    ASSERT_EQ(camera.nextFrame(frame, 1000), 0) << k;
    ASSERT_EQ(frame.image.size(), cv::Size(kWidth, kHeight)) << k;
    const double meanError =
        cv::norm(frame.image, testing::testPicture(k, kWidth, kHeight), cv::NORM_L1) /
        (kWidth * kHeight * 3);
    EXPECT_LT(meanError, 12) << "frame " << k << " decoded with " << chosen;
    EXPECT_FALSE(frame.encoded.empty());
  }
}

}  // namespace
}  // namespace rig::drivers
