// `rig stitch`: one camera's dual-fisheye frame -> equirect, from rig.yaml or the lens circles.
#include <iostream>
#include <string>

#include "calibration/lens_circle.h"
#include "calibration/rig_file.h"
#include "calibration/rig_stitching.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/lens/stitch_maps.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"

namespace {

using rig::cli::UsageError;

int runStitch(int argc, char** argv) {
  rig::cli::Options options(
      "stitch",
      "Turns a dual-fisheye frame (2S x S, front lens left, rear lens right) into an equirect\n"
      "of the same size, feathering the overlap of the two lenses. With --calib, the lenses of\n"
      "--camera in rig.yaml (and with --rectify its rectifying rotation, so top and bottom\n"
      "share one orientation with the baseline vertical). Without --calib, --lens-circles\n"
      "fits each lens's image circle and assumes an equidistant lens of --fov degrees.");
  options.required("in", "PNG", "dual-fisheye frame, 8-bit")
      .required("out", "PNG", "equirect to write")
      .value("calib", "FILE", "rig.yaml from rig calibrate")
      .value("camera", "top|bottom", "which camera of rig.yaml took the frame", "top")
      .flag("rectify", "fold in the camera's rectifying rotation (needs --calib)")
      .flag("lens-circles", "no calibration: lenses from the frame's lens circles")
      .value("fov", "DEG", "lens field of view for --lens-circles", "195");
  if (!options.parse(argc, argv)) return 0;
  const std::string input = options.text("in");
  const cv::Mat frame = rig::readPng(input);
  if (frame.cols != 2 * frame.rows) {
    throw rig::Error(input + ": " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                     " is not a dual-fisheye frame (width = 2 x height)");
  }
  cv::Mat equirect;
  if (options.has("calib")) {
    if (options.flagSet("lens-circles"))
      throw UsageError("--calib and --lens-circles exclude each other");
    const std::string camera = options.text("camera");
    if (camera != "top" && camera != "bottom") {
      throw UsageError("--camera: '" + camera + "' is neither top nor bottom");
    }
    const std::string path = options.text("calib");
    const rig::calibration::RigCalibration rig = rig::calibration::readRigFile(path);
    equirect = rig::calibration::stitchCameraFrame(
        rig, path,
        camera == "top" ? rig::calibration::RigCamera::Top : rig::calibration::RigCamera::Bottom,
        frame, input, options.flagSet("rectify"));
  } else if (options.flagSet("lens-circles")) {
    if (options.flagSet("rectify")) throw UsageError("--rectify needs --calib");
    const double fov = options.positive("fov");
    if (fov < 90 || fov > 270) throw UsageError("--fov must be 90..270 degrees");
    const auto lenses = rig::calibration::lensGuesses(frame, fov);
    const rig::lens::StitchMaps maps = rig::lens::buildStitchMaps(
        lenses[0], lenses[1], frame.cols, frame.rows, rig::Equirect(frame.cols, frame.rows));
    equirect = rig::lens::stitch(maps, frame);
    for (int side = 0; side < 2; ++side) {
      std::cout << (side == 0 ? "front" : "rear") << " lens: centre (" << lenses[side].centre.x()
                << ", " << lenses[side].centre.y() << "), focal " << lenses[side].focal
                << " px/rad\n";
    }
  } else {
    throw UsageError("give --calib rig.yaml or --lens-circles");
  }
  rig::writePng(options.text("out"), equirect);
  std::cout << "rig stitch: wrote " << options.text("out") << "\n";
  return 0;
}

}  // namespace

RIG_COMMAND("stitch", "dual-fisheye frame -> equirect (rig.yaml lenses, optional rectification)",
            runStitch);
