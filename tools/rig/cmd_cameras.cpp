// `rig cameras`: lists the attached cameras with their identity and capture modes.
#include <cerrno>
#include <iostream>

#include "drivers/camera.h"
#include "drivers/v4l2/v4l2_camera.h"
#include "drivers/v4l2/v4l2_system.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"

namespace {

constexpr const char* kSummary =
    "Lists attached cameras: every V4L2 capture node (UVC cameras, HDMI-to-UVC bridges) with\n"
    "its name, USB serial, bus path and modes. Use the serial or bus path to assign the top\n"
    "and bottom camera in the configuration.";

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
  if (found == 0) std::cout << "no V4L2 capture camera attached\n";
  return 0;
}

}  // namespace

RIG_COMMAND("cameras", "list attached cameras: identity (serial, bus path) and modes", runCameras);
