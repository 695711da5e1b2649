// The real rig for `rigd --config`: cameras chosen by their configured selectors (V4L2 or Gear
// 360), the GPIO button and LED. Nothing is opened here; the daemon opens what it drives.
#pragma once

#include <memory>

#include "firmware/rigd/config.h"
#include "firmware/rigd/daemon.h"

namespace rig::daemon {

class LiveRig {
 public:
  // Throws rig::Error naming the key when a selector names no attached V4L2 camera.
  explicit LiveRig(const DaemonConfig& config);
  ~LiveRig();
  Hardware hardware();

 private:
  std::unique_ptr<drivers::Camera> top_, bottom_;
  std::unique_ptr<drivers::Button> button_;
  std::unique_ptr<drivers::Led> led_;
};

}  // namespace rig::daemon
