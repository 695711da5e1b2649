// Building the live rig's drivers from the configuration.
#include "firmware/rigd/live_rig.h"

#include "drivers/camera_selector.h"
#include "drivers/gpio/gpio_button.h"
#include "drivers/gpio/gpio_led.h"
#include "drivers/gpio/gpio_line.h"
#include "drivers/live_camera.h"
#include "pipeline/core/error.h"

namespace rig::daemon {
LiveRig::LiveRig(const DaemonConfig& config) {
  auto make = [&](const std::string& spec, const char* key) -> std::unique_ptr<drivers::Camera> {
    drivers::CameraSelector selector;
    std::string error;
    if (!drivers::parseCameraSelector(spec, selector, error)) {
      throw rig::Error(std::string(key) + ": " + error);
    }
    auto camera = drivers::makeLiveCamera(selector, error);
    if (!camera) throw rig::Error(std::string(key) + ": '" + spec + "': " + error);
    return camera;
  };
  top_ = make(config.topCamera, "camera.top");
  bottom_ = make(config.bottomCamera, "camera.bottom");
  if (config.buttonLine >= 0) {
    button_ = std::make_unique<drivers::GpioButton>(
        drivers::makeGpiodInputLine(config.gpioChip, static_cast<unsigned>(config.buttonLine)),
        config.buttonActiveLow);
  }
  if (config.ledLine >= 0) {
    led_ = std::make_unique<drivers::GpioLed>(
        drivers::makeGpiodOutputLine(config.gpioChip, static_cast<unsigned>(config.ledLine)));
  }
}

LiveRig::~LiveRig() = default;

Hardware LiveRig::hardware() {
  Hardware hw;
  hw.top = top_.get();
  hw.bottom = bottom_.get();
  hw.button = button_.get();
  hw.led = led_.get();
  hw.clock = &drivers::monotonicClock();
  return hw;
}

}  // namespace rig::daemon
