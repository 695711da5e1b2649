// `rig light`: the illumination map at a 3D point from a top image and its depth.
#include <filesystem>
#include <iostream>
#include <string>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/envlight/near_field_light.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"
#include "tools/rig/light_inputs.h"

namespace {

// Nearer than this to the camera the map is the top image itself; asking for it is most likely
// a forgotten --at, so it is refused rather than silently answered.
constexpr double kMinDistanceFromCamera = 1e-3;

void moveIntoPlace(const std::string& from, const std::string& to) {
  std::error_code error;
  std::filesystem::rename(from, to, error);
  if (error) throw rig::Error(to + ": cannot write (" + error.message() + ")");
}

int runLight(int argc, char** argv) {
  rig::cli::Options options(
      "light",
      "Computes the illumination map (linear RGB EXR, plus an sRGB PNG preview beside it) at a "
      "3D point in the top camera frame (metres, x right, y down, z forward) from the near-field "
      "light of a capture: every pixel with depth is a point light.");
  options.required("top", "IMAGE", "top equirect image: linear EXR, or 8-bit sRGB PNG")
      .required("depth", "EXR", "radial depth of the top image (one channel, metres, 0 = none)")
      .required("at", "X,Y,Z", "the point, in free space and away from the camera centre")
      .value("size", "HxW", "size of the map", "512x1024")
      .flag("splat", "a light covers its pixel's footprint seen from the point (fewer holes)")
      .required("out", "MAP.EXR", "output map; the preview is written beside it as .png");
  if (!options.parse(argc, argv)) return 0;
  const std::string out = options.text("out");
  if (rig::cli::withExtension(out, ".exr") != out) {
    throw rig::cli::UsageError("--out: '" + out + "' must end in .exr");
  }
  const Eigen::Vector3d at = options.vector3("at");
  const cv::Size size = options.equirectSize("size");
  const rig::cli::LightInputs in =
      rig::cli::loadLightInputs(options.text("top"), options.text("depth"));
  const rig::envlight::NearFieldLight light(in.linearTop, in.depth);
  light.requireProbePoint(at, kMinDistanceFromCamera);
  rig::envlight::MapOptions mapOptions;
  mapOptions.splat = options.flagSet("splat");
  const cv::Mat map = light.illuminationMap(at, size, mapOptions);
  const std::string preview = rig::cli::withExtension(out, ".png");
  // The map and its preview are one result: both are written under temporary names and only
  // then moved into place, so a failure leaves neither a new map beside an old preview nor a
  // map without one.
  const std::string stem = out.substr(0, out.size() - 4);
  const std::string exrTemp = stem + ".partial.exr", pngTemp = stem + ".partial.png";
  try {
    rig::writeExr(exrTemp, map);
    rig::writePng(pngTemp, rig::linearToSrgb8(map, rig::cli::previewExposure(map)));
    moveIntoPlace(pngTemp, preview);
    moveIntoPlace(exrTemp, out);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(exrTemp, ignored);
    std::filesystem::remove(pngTemp, ignored);
    throw;
  }
  std::cout << "wrote " << out << " and " << preview << "\n";
  return 0;
}

}  // namespace

RIG_COMMAND("light", "illumination map at a 3D point from the near-field light", runLight);
