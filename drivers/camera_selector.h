// Choosing a camera by configuration (serial number or bus path), so the top and bottom camera
// keep their roles whatever order they enumerate in.
#pragma once

#include <string>

#include "drivers/camera.h"

namespace rig::drivers {

struct CameraSelector {
  std::string driver;   // "v4l2" or "gear360"
  std::string node;     // v4l2: /dev/videoN
  std::string serial;   // USB serial number
  std::string busPath;  // v4l2 bus_info ("usb-0000:01:00.0-1.2") or USB port path ("1-1.2")
};

// Parses "/dev/video0", "v4l2:serial=ABC", "v4l2:bus=usb-0000:01:00.0-1.2", "gear360",
// "gear360:serial=R210...", "gear360:port=1-1.2". Returns false with `error` naming the text.
bool parseCameraSelector(const std::string& text, CameraSelector& selector, std::string& error);

// Whether an opened camera's identity is the one selected (empty selector fields match all).
bool selects(const CameraSelector& selector, const CameraIdentity& identity);

}  // namespace rig::drivers
