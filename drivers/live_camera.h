// The real camera a selector names (a Gear 360 over USB or a V4L2 node), shared by the rig
// command line and the daemon.
#pragma once

#include <memory>
#include <string>

#include "drivers/camera.h"
#include "drivers/camera_selector.h"

namespace rig::drivers {

// A camera ready to open for `selector`: a Gear 360 owns its own USB bus (opened with the
// camera, closed when the camera is destroyed); a V4L2 camera is the named node, or the
// attached node whose identity the selector matches. nullptr with `error` set when no attached
// V4L2 camera matches.
std::unique_ptr<Camera> makeLiveCamera(const CameraSelector& selector, std::string& error);

}  // namespace rig::drivers
