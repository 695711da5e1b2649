// A UVC camera on one V4L2 video node: formats, mmap streaming with poll, controls, unplug.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "drivers/camera.h"
#include "drivers/clock.h"
#include "drivers/v4l2/v4l2_system.h"

namespace rig::drivers {

class V4l2Camera final : public Camera {
 public:
  // Nothing is opened here. `clock` is the one poll() waits on (the fake's, in tests).
  V4l2Camera(std::string devicePath, V4l2System& system, Clock& clock = monotonicClock());
  ~V4l2Camera() override;

  int open() override;
  void close() override;
  CameraIdentity identity() const override;
  // MJPEG and YUYV modes, each discrete size at each discrete frame rate.
  std::vector<CameraMode> modes() override;
  int configure(const CameraMode& mode) override;
  int start() override;
  int stop() override;
  int nextFrame(Frame& frame, int timeoutMs) override;
  int setControls(const CameraControls& controls) override;
  int getControls(CameraControls& controls) override;
  bool pollEvent(CameraEvent& event) override;

  static constexpr unsigned kBufferCount = 4;

 private:
  struct MappedBuffer {
    void* address = nullptr;
    size_t length = 0;
  };

  int xioctl(unsigned long request, void* argument, const char* what);
  // Releases buffers and streaming state; errors are ignored (the device may be gone).
  void teardownStreaming();
  int deviceLost(int error, const char* what);
  int decode(const MappedBuffer& buffer, uint32_t bytesUsed, Frame& frame);
  void pushEvent(CameraEvent::Kind kind, uint64_t count = 0);

  std::string path_;
  V4l2System& system_;
  Clock& clock_;
  int fd_ = -1;
  CameraIdentity identity_;
  CameraMode mode_;
  uint32_t bytesPerLine_ = 0;
  std::vector<MappedBuffer> buffers_;
  bool streaming_ = false;
  bool lost_ = false;
  std::optional<uint32_t> lastSequence_;
  std::deque<CameraEvent> events_;
};

// The V4L2 pixel format code of an encoding (0 for none) and back.
uint32_t v4l2PixelFormat(FrameEncoding encoding);
FrameEncoding encodingFromV4l2(uint32_t pixelFormat);

}  // namespace rig::drivers
