// A fake V4L2 kernel: UVC-like video nodes that implement the semantics of the calls the V4L2
// driver makes, stream frames on a FakeClock, and can be unplugged and replugged.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drivers/fake/fake_clock.h"
#include "drivers/frame.h"
#include "drivers/v4l2/v4l2_system.h"

namespace rig::drivers {

struct FakeV4l2Mode {
  FrameEncoding encoding;  // Mjpeg or Yuyv
  int width;
  int height;
  std::vector<int> fps;  // discrete rates
};

struct FakeV4l2DeviceConfig {
  std::string card = "Fake UVC Camera";
  std::string busInfo = "usb-0000:01:00.0-1.1";
  std::string serial = "FAKE0001";
  std::vector<FakeV4l2Mode> modes = {{FrameEncoding::Mjpeg, 128, 64, {30, 15}},
                                     {FrameEncoding::Yuyv, 128, 64, {15}}};
  // The scene; each frame is it scaled to the mode and brightened by exposure and gain.
  cv::Mat sceneRgb;
  // Faults, by frame sequence number.
  std::set<uint32_t> errorSequences;         // delivered with V4L2_BUF_FLAG_ERROR
  std::set<uint32_t> truncateSequences;      // delivered cut short (undecodable MJPEG)
  std::optional<uint32_t> unplugAtSequence;  // the device vanishes instead of this frame
  // Controls whose writes the camera's firmware rejects: uvcvideo answers VIDIOC_S_CTRL with
  // EIO (a UVC request error), the device staying plugged in.
  std::set<uint32_t> rejectedControls;
  // Buffer timestamps jitter by up to +-jitterNs (at most 8 ms) around their nominal time.
  int64_t jitterNs = 0;
};

class FakeV4l2System final : public V4l2System {
 public:
  explicit FakeV4l2System(FakeClock& clock);
  ~FakeV4l2System() override;

  void addDevice(const std::string& path, FakeV4l2DeviceConfig config);
  // Unplug: the node disappears, calls on open descriptors fail with ENODEV, poll says POLLERR.
  void unplug(const std::string& path);
  // The device comes back (as a fresh device; old descriptors stay dead).
  void replug(const std::string& path);
  bool pluggedIn(const std::string& path) const;

  // Inspection for tests.
  int openDescriptors() const { return static_cast<int>(descriptors_.size()); }
  int mappedBuffers() const { return mappedCount_; }
  int controlValue(const std::string& path, uint32_t id) const;
  uint32_t framesProduced(const std::string& path) const;
  // Captures the frames due by now into queued buffers (what the kernel does in the
  // background), so a benchmark can keep that work out of its timing.
  void produceFrames(const std::string& path);

  int open(const std::string& path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* argument) override;
  void* mmap(size_t length, int protection, int flags, int fd, int64_t offset, int& error) override;
  int munmap(void* address, size_t length) override;
  int poll(int fd, short events, int timeoutMs, short& revents) override;
  std::string usbSerial(const std::string& devicePath) override;
  std::vector<std::string> videoNodes() override;

  struct Device;

 private:
  Device* deviceOf(int fd, int& error);

  FakeClock& clock_;
  std::map<std::string, std::shared_ptr<Device>> devices_;
  std::map<int, std::shared_ptr<Device>> descriptors_;
  int nextFd_ = 100;
  int mappedCount_ = 0;
};

}  // namespace rig::drivers
