// The camera interface every capture driver implements (V4L2, Gear 360, replay, fakes).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/frame.h"

namespace rig::drivers {

// Who a camera is, so the top and bottom camera are assigned by configuration, not by the
// order in which they enumerate.
struct CameraIdentity {
  std::string driver;   // "v4l2", "gear360", "replay", ...
  std::string name;     // the device's own name (V4L2 card, USB product)
  std::string serial;   // USB serial number when there is one
  std::string busPath;  // stable physical location: "usb-0000:01:00.0-1.2", "1-1.2"
  std::string node;     // what was opened: "/dev/video0", a recording folder
};

struct CameraMode {
  FrameEncoding encoding = FrameEncoding::None;
  int width = 0;
  int height = 0;
  double fps = 0;  // 0 = not reported
};

// Exposure and white balance, so the two cameras can be matched and bracketed. An unset field
// is left as the camera has it.
struct CameraControls {
  std::optional<bool> autoExposure;
  std::optional<int> exposureTime100us;  // manual exposure, V4L2's unit (100 microseconds)
  std::optional<int> gain;
  std::optional<bool> autoWhiteBalance;  // false locks the white balance where it is
  std::optional<int> whiteBalanceKelvin;
};

// `into` with every field that `changes` sets replaced, the others kept (as a camera applies a
// partial control set).
void applyControlChanges(CameraControls& into, const CameraControls& changes);

struct CameraEvent {
  enum class Kind { Unplugged, Replugged, FramesDropped, CorruptFrame };
  Kind kind = Kind::Unplugged;
  int64_t monotonicNs = 0;
  uint64_t count = 0;  // frames dropped, for FramesDropped
};

const char* cameraEventName(CameraEvent::Kind kind);

// Error codes (negative errno) shared by all cameras:
//   -EAGAIN    no frame within the timeout
//   -ENODEV    the device is gone (unplugged); close() and open() again once it is back
//   -EBADMSG   a frame arrived but could not be decoded (the stream goes on)
//   -EINVAL    a mode or control the camera does not support
// Constructors never touch the device; open() does.
class Camera {
 public:
  virtual ~Camera() = default;
  virtual int open() = 0;
  // Stops streaming and releases the device; safe to call at any time, also after ENODEV.
  virtual void close() = 0;
  virtual CameraIdentity identity() const = 0;
  virtual std::vector<CameraMode> modes() = 0;
  // Selects a mode from modes(); before start().
  virtual int configure(const CameraMode& mode) = 0;
  virtual int start() = 0;
  virtual int stop() = 0;
  // Waits at most timeoutMs for the next frame.
  virtual int nextFrame(Frame& frame, int timeoutMs) = 0;
  virtual int setControls(const CameraControls& controls) = 0;
  virtual int getControls(CameraControls& controls) = 0;
  // Takes the next pending event (unplug, replug, drops); false when there is none.
  virtual bool pollEvent(CameraEvent& event) = 0;
};

}  // namespace rig::drivers
