// The USB bus through libusb 1.0: a context whose events are handled on its own thread,
// enumeration and hotplug by VID/PID, identity (serial, port path), bulk transports, reset.
#pragma once

#include <memory>

#include "drivers/usb_bus.h"

namespace rig::drivers {

// Nothing is initialised until open().
std::unique_ptr<UsbBus> makeLibusbBus();

}  // namespace rig::drivers
