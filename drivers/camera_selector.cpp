// Camera selectors: "driver:key=value" text to fields, and matching against identities.
#include "drivers/camera_selector.h"

namespace rig::drivers {

bool parseCameraSelector(const std::string& text, CameraSelector& selector, std::string& error) {
  selector = CameraSelector{};
  if (text.rfind("/dev/", 0) == 0) {
    selector.driver = "v4l2";
    selector.node = text;
    return true;
  }
  const size_t colon = text.find(':');
  selector.driver = text.substr(0, colon);
  if (selector.driver != "v4l2" && selector.driver != "gear360") {
    error = "camera '" + text + "': expected /dev/videoN, v4l2:serial=S, v4l2:bus=B, gear360, " +
            "gear360:serial=S or gear360:port=P";
    return false;
  }
  if (colon == std::string::npos) {
    if (selector.driver == "v4l2") {
      error = "camera '" + text + "': v4l2 needs serial=S or bus=B";
      return false;
    }
    return true;
  }
  const std::string rest = text.substr(colon + 1);
  const size_t equals = rest.find('=');
  const std::string key = rest.substr(0, equals);
  const std::string value = equals == std::string::npos ? "" : rest.substr(equals + 1);
  if (value.empty()) {
    error = "camera '" + text + "': '" + rest + "' is not key=value";
    return false;
  }
  if (key == "serial") {
    selector.serial = value;
  } else if (key == "bus" || key == "port") {
    selector.busPath = value;
  } else {
    error = "camera '" + text + "': unknown key '" + key + "' (serial, bus or port)";
    return false;
  }
  return true;
}

bool selects(const CameraSelector& selector, const CameraIdentity& identity) {
  if (!selector.driver.empty() && selector.driver != identity.driver) return false;
  if (!selector.node.empty() && selector.node != identity.node) return false;
  if (!selector.serial.empty() && selector.serial != identity.serial) return false;
  if (!selector.busPath.empty() && selector.busPath != identity.busPath) return false;
  return true;
}

}  // namespace rig::drivers
