// JSON of a camera's identity and controls.
#include "drivers/camera_json.h"

namespace rig::drivers {

nlohmann::json cameraIdentityJson(const CameraIdentity& identity) {
  return {{"driver", identity.driver},
          {"name", identity.name},
          {"serial", identity.serial},
          {"bus_path", identity.busPath},
          {"node", identity.node}};
}

nlohmann::json cameraControlsJson(const CameraControls& c) {
  nlohmann::json j = nlohmann::json::object();
  if (c.autoExposure) j["auto_exposure"] = *c.autoExposure;
  if (c.exposureTime100us) j["exposure_time_100us"] = *c.exposureTime100us;
  if (c.gain) j["gain"] = *c.gain;
  if (c.autoWhiteBalance) j["auto_white_balance"] = *c.autoWhiteBalance;
  if (c.whiteBalanceKelvin) j["white_balance_kelvin"] = *c.whiteBalanceKelvin;
  return j;
}

}  // namespace rig::drivers
