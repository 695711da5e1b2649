// The V4L2 camera driver against the fake V4L2 kernel: discovery, streaming, timestamps,
// controls, drops, corrupt frames, unplug mid-stream and recovery after replug.
#include <gtest/gtest.h>

#include <linux/videodev2.h>

#include <cerrno>

#include "drivers/fake/fake_clock.h"
#include "drivers/fake/fake_v4l2.h"
#include "drivers/log.h"
#include "drivers/v4l2/v4l2_camera.h"

namespace rig::drivers {
namespace {

constexpr const char* kNode = "/dev/video0";

class QuietLog {
 public:
  QuietLog()
      : previous_(setLogSink([this](LogLevel, const std::string& m) { messages.push_back(m); })) {}
  ~QuietLog() { setLogSink(previous_); }
  std::vector<std::string> messages;

 private:
  LogSink previous_;
};

cv::Mat scene() {
  cv::Mat image(64, 128, CV_8UC3, cv::Scalar(60, 100, 140));
  image(cv::Rect(10, 10, 30, 20)).setTo(cv::Scalar(200, 40, 30));
  return image;
}

FakeV4l2DeviceConfig config() {
  FakeV4l2DeviceConfig c;
  c.sceneRgb = scene();
  return c;
}

class V4l2CameraTest : public ::testing::Test {
 protected:
  V4l2CameraTest() : system(clock) {}
  void addDevice(FakeV4l2DeviceConfig c = config()) { system.addDevice(kNode, std::move(c)); }
  void startMode(V4l2Camera& camera, FrameEncoding encoding, double fps) {
    ASSERT_EQ(camera.open(), 0);
    ASSERT_EQ(camera.configure({encoding, 128, 64, fps}), 0);
    ASSERT_EQ(camera.start(), 0);
  }

  FakeClock clock;
  FakeV4l2System system;
  QuietLog log;
};

TEST_F(V4l2CameraTest, ReportsIdentityAndEveryModeAtEveryRate) {
  addDevice();
  V4l2Camera camera(kNode, system, clock);
  EXPECT_EQ(system.openDescriptors(), 0) << "the constructor must not touch the device";
  ASSERT_EQ(camera.open(), 0);
  const CameraIdentity identity = camera.identity();
  EXPECT_EQ(identity.driver, "v4l2");
  EXPECT_EQ(identity.name, "Fake UVC Camera");
  EXPECT_EQ(identity.busPath, "usb-0000:01:00.0-1.1");
  EXPECT_EQ(identity.serial, "FAKE0001");
  const auto modes = camera.modes();
  ASSERT_EQ(modes.size(), 3u);
  EXPECT_EQ(modes[0].encoding, FrameEncoding::Mjpeg);
  EXPECT_EQ(modes[0].fps, 30);
  EXPECT_EQ(modes[1].fps, 15);
  EXPECT_EQ(modes[2].encoding, FrameEncoding::Yuyv);
  EXPECT_EQ(camera.configure({FrameEncoding::Mjpeg, 640, 480, 30}), -EINVAL);
  camera.close();
  EXPECT_EQ(system.openDescriptors(), 0);
}

TEST_F(V4l2CameraTest, StreamsMjpegWithKernelTimestampsAndSequenceNumbers) {
  addDevice();
  V4l2Camera camera(kNode, system, clock);
  startMode(camera, FrameEncoding::Mjpeg, 30);
  EXPECT_EQ(system.mappedBuffers(), int(V4l2Camera::kBufferCount));
  Frame frame;
  int64_t previous = 0;
  for (uint64_t i = 0; i < 8; ++i) {
    ASSERT_EQ(camera.nextFrame(frame, 200), 0);
    EXPECT_EQ(frame.sequence, i);
    EXPECT_EQ(frame.encoding, FrameEncoding::Mjpeg);
    EXPECT_FALSE(frame.encoded.empty());
    ASSERT_EQ(frame.image.size(), cv::Size(128, 64));
    EXPECT_LE(frame.monotonicNs, clock.nowNs());
    if (i > 0) {
      EXPECT_NEAR(double(frame.monotonicNs - previous), 1e9 / 30, 1e3);
    }
    previous = frame.monotonicNs;
  }
  // The picture is the scene (JPEG is lossy: compare means).
  const cv::Scalar mean = cv::mean(frame.image(cv::Rect(60, 30, 40, 20)));
  EXPECT_NEAR(mean[0], 60, 6);
  EXPECT_NEAR(mean[2], 140, 6);
  EXPECT_EQ(camera.stop(), 0);
  EXPECT_EQ(system.mappedBuffers(), 0);
  EXPECT_EQ(camera.nextFrame(frame, 10), -EBADF);
}

TEST_F(V4l2CameraTest, StreamsYuyvAt15Fps) {
  addDevice();
  V4l2Camera camera(kNode, system, clock);
  startMode(camera, FrameEncoding::Yuyv, 15);
  Frame first, second;
  ASSERT_EQ(camera.nextFrame(first, 200), 0);
  ASSERT_EQ(camera.nextFrame(second, 200), 0);
  EXPECT_NEAR(double(second.monotonicNs - first.monotonicNs), 1e9 / 15, 1e3);
  EXPECT_EQ(second.encoding, FrameEncoding::Yuyv);
  const cv::Vec3b inside = second.image.at<cv::Vec3b>(20, 20);
  EXPECT_NEAR(inside[0], 200, 8);
  EXPECT_NEAR(inside[1], 40, 8);
  EXPECT_NEAR(inside[2], 30, 8);
}

TEST_F(V4l2CameraTest, TimesOutWhenNoFrameIsDue) {
  addDevice();
  V4l2Camera camera(kNode, system, clock);
  startMode(camera, FrameEncoding::Mjpeg, 15);
  Frame frame;
  const int64_t before = clock.nowNs();
  EXPECT_EQ(camera.nextFrame(frame, 20), -EAGAIN);
  EXPECT_EQ(clock.nowNs() - before, 20000000);
  EXPECT_EQ(camera.nextFrame(frame, 100), 0);
}

TEST_F(V4l2CameraTest, ManualExposureAndGainChangeThePictureAndReadBack) {
  addDevice();
  V4l2Camera camera(kNode, system, clock);
  startMode(camera, FrameEncoding::Yuyv, 15);
  Frame before, after;
  ASSERT_EQ(camera.nextFrame(before, 200), 0);
  CameraControls controls;
  controls.autoExposure = false;
  controls.exposureTime100us = 78;  // half the default
  controls.gain = 0;
  controls.autoWhiteBalance = false;
  controls.whiteBalanceKelvin = 5000;
  ASSERT_EQ(camera.setControls(controls), 0);
  EXPECT_EQ(system.controlValue(kNode, V4L2_CID_EXPOSURE_AUTO), V4L2_EXPOSURE_MANUAL);
  EXPECT_EQ(system.controlValue(kNode, V4L2_CID_WHITE_BALANCE_TEMPERATURE), 5000);
  // Frames already queued were exposed before; look a few frames later.
  for (int i = 0; i < 6; ++i) ASSERT_EQ(camera.nextFrame(after, 200), 0);
  EXPECT_NEAR(cv::mean(after.image)[2], cv::mean(before.image)[2] / 2, 4);
  CameraControls readBack;
  ASSERT_EQ(camera.getControls(readBack), 0);
  EXPECT_EQ(readBack.autoExposure, false);
  EXPECT_EQ(readBack.exposureTime100us, 78);
  EXPECT_EQ(readBack.autoWhiteBalance, false);
  EXPECT_EQ(readBack.whiteBalanceKelvin, 5000);
  CameraControls bad;
  bad.gain = 1000;
  EXPECT_EQ(camera.setControls(bad), -ERANGE);
  ASSERT_FALSE(log.messages.empty());
  EXPECT_NE(log.messages.back().find("gain"), std::string::npos) << log.messages.back();
}

// A control the firmware rejects (uvcvideo: EIO) is an error of that call, not an unplug: the
// stream goes on and no Unplugged event is raised.
TEST_F(V4l2CameraTest, ARejectedControlIsAnErrorNotAnUnplug) {
  FakeV4l2DeviceConfig c = config();
  c.rejectedControls = {V4L2_CID_WHITE_BALANCE_TEMPERATURE};
  addDevice(c);
  V4l2Camera camera(kNode, system, clock);
  startMode(camera, FrameEncoding::Mjpeg, 30);
  Frame frame;
  ASSERT_EQ(camera.nextFrame(frame, 200), 0);
  CameraControls controls;
  controls.autoWhiteBalance = false;
  controls.whiteBalanceKelvin = 5000;
  EXPECT_EQ(camera.setControls(controls), -EIO);
  EXPECT_EQ(camera.nextFrame(frame, 200), 0) << "the camera is still streaming";
  CameraEvent event;
  while (camera.pollEvent(event)) EXPECT_NE(event.kind, CameraEvent::Kind::Unplugged);
  CameraControls readBack;
  EXPECT_EQ(camera.getControls(readBack), 0);
}

TEST_F(V4l2CameraTest, FramesDroppedWhileTheApplicationIsSlowAreReported) {
  addDevice();
  V4l2Camera camera(kNode, system, clock);
  startMode(camera, FrameEncoding::Mjpeg, 30);
  Frame frame;
  ASSERT_EQ(camera.nextFrame(frame, 200), 0);
  // 10 frame periods without dequeuing: 4 buffers fill, the other frames are lost.
  clock.advanceNs(10 * 33333333);
  std::vector<uint64_t> sequences;
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(camera.nextFrame(frame, 200), 0);
    sequences.push_back(frame.sequence);
  }
  EXPECT_EQ(sequences[0], 1u);
  EXPECT_GT(sequences[4], sequences[3] + 1) << "a gap after the queued buffers";
  CameraEvent event;
  bool dropped = false;
  while (camera.pollEvent(event)) dropped |= event.kind == CameraEvent::Kind::FramesDropped;
  EXPECT_TRUE(dropped);
}

TEST_F(V4l2CameraTest, CorruptFramesAreSkippedAndTheStreamGoesOn) {
  FakeV4l2DeviceConfig c = config();
  c.errorSequences = {2};
  c.truncateSequences = {4};
  addDevice(c);
  V4l2Camera camera(kNode, system, clock);
  startMode(camera, FrameEncoding::Mjpeg, 30);
  std::vector<int> results;
  Frame frame;
  for (int i = 0; i < 6; ++i) results.push_back(camera.nextFrame(frame, 200));
  EXPECT_EQ(results, (std::vector<int>{0, 0, -EBADMSG, 0, -EBADMSG, 0}));
  EXPECT_EQ(frame.sequence, 5u);
}

TEST_F(V4l2CameraTest, UnplugMidStreamIsACleanErrorAndReplugRecovers) {
  FakeV4l2DeviceConfig c = config();
  c.unplugAtSequence = 4;
  addDevice(c);
  V4l2Camera camera(kNode, system, clock);
  startMode(camera, FrameEncoding::Mjpeg, 30);
  Frame frame;
  for (int i = 0; i < 4; ++i) ASSERT_EQ(camera.nextFrame(frame, 200), 0);
  EXPECT_EQ(camera.nextFrame(frame, 200), -ENODEV);
  EXPECT_EQ(camera.nextFrame(frame, 200), -ENODEV);
  ASSERT_FALSE(log.messages.empty());
  EXPECT_NE(log.messages.front().find(kNode), std::string::npos) << log.messages.front();
  CameraEvent event;
  ASSERT_TRUE(camera.pollEvent(event));
  EXPECT_EQ(event.kind, CameraEvent::Kind::Unplugged);
  camera.close();
  EXPECT_EQ(system.mappedBuffers(), 0) << "every buffer unmapped";
  EXPECT_EQ(system.openDescriptors(), 0) << "descriptor closed";
  EXPECT_EQ(camera.open(), -ENOENT) << "the node is gone";
  system.replug(kNode);
  ASSERT_EQ(camera.open(), 0);
  ASSERT_TRUE(camera.pollEvent(event));
  EXPECT_EQ(event.kind, CameraEvent::Kind::Replugged);
  ASSERT_EQ(camera.configure({FrameEncoding::Mjpeg, 128, 64, 30}), 0);
  ASSERT_EQ(camera.start(), 0);
  ASSERT_EQ(camera.nextFrame(frame, 200), 0);
  EXPECT_EQ(frame.sequence, 0u);
  EXPECT_FALSE(frame.image.empty());
}

TEST(FakeV4l2, EnforcesTheKernelsOrderingRules) {
  FakeClock clock;
  FakeV4l2System system(clock);
  system.addDevice(kNode, {});
  const int fd = system.open(kNode, 02 /* O_RDWR */);
  ASSERT_GE(fd, 0);
  v4l2_format format{};
  format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  format.fmt.pix.pixelformat = V4L2_PIX_FMT_MJPEG;
  format.fmt.pix.width = 128;
  format.fmt.pix.height = 64;
  ASSERT_EQ(system.ioctl(fd, VIDIOC_S_FMT, &format), 0);
  v4l2_requestbuffers request{};
  request.count = 2;
  request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  request.memory = V4L2_MEMORY_MMAP;
  ASSERT_EQ(system.ioctl(fd, VIDIOC_REQBUFS, &request), 0);
  EXPECT_EQ(system.ioctl(fd, VIDIOC_S_FMT, &format), -EBUSY) << "format is fixed once allocated";
  v4l2_buffer buffer{};
  buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buffer.memory = V4L2_MEMORY_MMAP;
  ASSERT_EQ(system.ioctl(fd, VIDIOC_QUERYBUF, &buffer), 0);
  int error = 0;
  void* address = system.mmap(buffer.length, 3, 1, fd, buffer.m.offset, error);
  ASSERT_NE(address, nullptr);
  request.count = 0;
  EXPECT_EQ(system.ioctl(fd, VIDIOC_REQBUFS, &request), -EBUSY) << "still mapped";
  EXPECT_EQ(system.ioctl(fd, VIDIOC_DQBUF, &buffer), -EINVAL) << "not streaming";
  ASSERT_EQ(system.ioctl(fd, VIDIOC_QBUF, &buffer), 0);
  EXPECT_EQ(system.ioctl(fd, VIDIOC_QBUF, &buffer), -EINVAL) << "queued twice";
  EXPECT_EQ(system.ioctl(fd, 0x12345678, &buffer), -ENOTTY);
  ASSERT_EQ(system.munmap(address, buffer.length), 0);
  EXPECT_EQ(system.ioctl(fd, VIDIOC_REQBUFS, &request), 0);
  EXPECT_EQ(system.close(fd), 0);
}

}  // namespace
}  // namespace rig::drivers

namespace rig::drivers {
namespace {

// On a machine with a UVC camera: the same driver on the real kernel.
TEST(RealV4l2Camera, StreamsFromTheFirstCaptureNodeWhenAttached) {
  V4l2System& system = realV4l2System();
  const LogSink previous = setLogSink([](LogLevel, const std::string&) {});
  std::unique_ptr<V4l2Camera> camera;
  for (const std::string& node : system.videoNodes()) {
    auto candidate = std::make_unique<V4l2Camera>(node, system);
    if (candidate->open() == 0 && !candidate->modes().empty()) {
      camera = std::move(candidate);
      break;
    }
  }
  setLogSink(previous);
  if (!camera) GTEST_SKIP() << "no V4L2 capture device attached";
  const CameraMode mode = camera->modes().front();
  ASSERT_EQ(camera->configure(mode), 0);
  ASSERT_EQ(camera->start(), 0);
  Frame frame;
  int status = -EAGAIN;
  for (int i = 0; i < 5 && status != 0; ++i) status = camera->nextFrame(frame, 2000);
  ASSERT_EQ(status, 0);
  EXPECT_EQ(frame.image.size(), cv::Size(mode.width, mode.height));
  EXPECT_GT(frame.monotonicNs, 0);
}

}  // namespace
}  // namespace rig::drivers

#include "drivers/camera_selector.h"

namespace rig::drivers {
namespace {

TEST(CameraSelector, ParsesEveryFormAndRejectsOthers) {
  CameraSelector s;
  std::string error;
  ASSERT_TRUE(parseCameraSelector("/dev/video2", s, error));
  EXPECT_EQ(s.driver, "v4l2");
  EXPECT_EQ(s.node, "/dev/video2");
  ASSERT_TRUE(parseCameraSelector("v4l2:bus=usb-0000:01:00.0-1.2", s, error));
  EXPECT_EQ(s.busPath, "usb-0000:01:00.0-1.2") << "colons inside the value are kept";
  ASSERT_TRUE(parseCameraSelector("gear360:port=1-1.2", s, error));
  EXPECT_EQ(s.driver, "gear360");
  EXPECT_EQ(s.busPath, "1-1.2");
  ASSERT_TRUE(parseCameraSelector("gear360", s, error));
  EXPECT_FALSE(parseCameraSelector("v4l2", s, error));
  EXPECT_FALSE(parseCameraSelector("v4l2:colour=red", s, error));
  EXPECT_NE(error.find("colour"), std::string::npos);
  EXPECT_FALSE(parseCameraSelector("webcam", s, error));
  EXPECT_FALSE(parseCameraSelector("v4l2:serial=", s, error));
}

TEST(CameraSelector, PicksTheTopAndBottomCameraByIdentityNotOrder) {
  FakeClock clock;
  FakeV4l2System system(clock);
  FakeV4l2DeviceConfig bottom, top;
  bottom.serial = "CAM-B";
  bottom.busInfo = "usb-0000:01:00.0-1.1";
  top.serial = "CAM-T";
  top.busInfo = "usb-0000:01:00.0-1.2";
  system.addDevice("/dev/video0", bottom);  // enumerates first
  system.addDevice("/dev/video2", top);
  CameraSelector wantTop, wantBottom;
  std::string error;
  ASSERT_TRUE(parseCameraSelector("v4l2:serial=CAM-T", wantTop, error));
  ASSERT_TRUE(parseCameraSelector("v4l2:bus=usb-0000:01:00.0-1.1", wantBottom, error));
  std::string topNode, bottomNode;
  for (const std::string& node : system.videoNodes()) {
    V4l2Camera camera(node, system, clock);
    ASSERT_EQ(camera.open(), 0);
    if (selects(wantTop, camera.identity())) topNode = node;
    if (selects(wantBottom, camera.identity())) bottomNode = node;
  }
  EXPECT_EQ(topNode, "/dev/video2");
  EXPECT_EQ(bottomNode, "/dev/video0");
}

}  // namespace
}  // namespace rig::drivers
