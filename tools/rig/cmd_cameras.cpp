// `rig cameras`: lists the attached cameras with their identity and capture modes.
#include <cerrno>
#include <iostream>

#include "drivers/camera.h"
#include "drivers/gear360/protocol.h"
#include "drivers/usb/libusb_bus.h"
#include "drivers/v4l2/v4l2_camera.h"
#include "drivers/v4l2/v4l2_system.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"

namespace {

constexpr const char* kSummary =
    "Lists attached cameras: every V4L2 capture node (UVC cameras, HDMI-to-UVC bridges) with\n"
    "its name, USB serial, bus path and modes, and every Samsung Gear 360 (2017) on USB, in MTP\n"
    "mode (04e8:6860) or already switched to VR360 (04e8:a50c), with its serial and port path.\n"
    "Use the serial or bus path to assign the top and bottom camera in the configuration.";

int runCameras(int argc, char** argv) {
  rig::cli::Options options("cameras", kSummary);
  if (!options.parse(argc, argv)) return 0;
  int found = 0;
  auto& system = rig::drivers::realV4l2System();
  for (const std::string& node : system.videoNodes()) {
    rig::drivers::V4l2Camera camera(node, system);
    if (camera.open() != 0) continue;  // metadata nodes, devices in use
    const auto identity = camera.identity();
    std::cout << node << ": " << identity.name << "  serial "
              << (identity.serial.empty() ? "-" : identity.serial) << "  bus " << identity.busPath
              << "\n";
    for (const auto& mode : camera.modes()) {
      std::cout << "    " << rig::drivers::encodingName(mode.encoding) << " " << mode.width << "x"
                << mode.height;
      if (mode.fps > 0) std::cout << " @ " << mode.fps << " fps";
      std::cout << "\n";
    }
    camera.close();
    ++found;
  }
  auto bus = rig::drivers::makeLibusbBus();
  if (bus->open() == 0) {
    namespace g = rig::drivers::gear360;
    for (const uint16_t product : {g::kMtpProductId, g::kVr360ProductId}) {
      for (const auto& device : bus->devices(g::kVendorId, product)) {
        std::cout << "usb:" << device.portPath << ": Samsung Gear 360 (SM-R210), "
                  << (product == g::kMtpProductId ? "MTP mode" : "VR360 mode") << "  serial "
                  << (device.serial.empty() ? "-" : device.serial) << "\n";
        for (const auto& profile : g::streamProfiles()) {
          std::cout << "    hevc " << profile.width << "x" << profile.height << " @ " << profile.fps
                    << " fps (stream profile " << profile.profile << ")\n";
        }
        ++found;
      }
    }
    bus->close();
  }
  if (found == 0) std::cout << "no camera attached (no V4L2 capture node, no Gear 360 on USB)\n";
  return 0;
}

}  // namespace

RIG_COMMAND("cameras", "list attached cameras: identity (serial, bus path) and modes", runCameras);
