// JSON of a camera's identity and controls, as capture.json, rigd's manifests and recordings
// store them (one spelling of the field names for all of them).
#pragma once

#include <nlohmann/json.hpp>

#include "drivers/camera.h"

namespace rig::drivers {

// {"driver", "name", "serial", "bus_path", "node"}.
nlohmann::json cameraIdentityJson(const CameraIdentity& identity);
// Only the controls that are set: auto_exposure, exposure_time_100us, gain,
// auto_white_balance, white_balance_kelvin.
nlohmann::json cameraControlsJson(const CameraControls& controls);

}  // namespace rig::drivers
