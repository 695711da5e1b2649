// `rig calibrate`: fits rig.yaml (lenses, rig pose, rectification) to checkerboard captures.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>

#include <opencv2/imgproc.hpp>

#include "calibration/rig_calibrator.h"
#include "calibration/rig_file.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"

namespace {

namespace fs = std::filesystem;
using rig::cli::UsageError;

rig::calibration::BoardSpec parseBoard(const std::string& text, double square) {
  rig::calibration::BoardSpec board;
  const size_t x = text.find('x');
  try {
    size_t used = 0;
    if (x == std::string::npos) throw std::invalid_argument(text);
    board.columns = std::stoi(text.substr(0, x), &used);
    if (used != x) throw std::invalid_argument(text);
    board.rows = std::stoi(text.substr(x + 1), &used);
    if (used != text.size() - x - 1) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw UsageError("--board: '" + text + "' is not COLUMNSxROWS of inner corners, e.g. 9x6");
  }
  board.square = square;
  return board;
}

// top_<id>.png with bottom_<id>.png, sorted by id.
std::vector<rig::calibration::CalibrationPair> readCaptures(const std::string& directory) {
  if (!fs::is_directory(directory)) throw rig::Error(directory + ": not a directory");
  std::map<std::string, std::pair<std::string, std::string>> files;
  for (const auto& entry : fs::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".png") continue;
    const std::string stem = entry.path().stem().string();
    if (stem.rfind("top_", 0) == 0) files[stem.substr(4)].first = entry.path().string();
    if (stem.rfind("bottom_", 0) == 0) files[stem.substr(7)].second = entry.path().string();
  }
  std::vector<rig::calibration::CalibrationPair> pairs;
  for (const auto& [id, paths] : files) {
    if (paths.first.empty()) throw rig::Error(paths.second + ": no matching top_" + id + ".png");
    if (paths.second.empty()) throw rig::Error(paths.first + ": no matching bottom_" + id + ".png");
    rig::calibration::CalibrationPair pair;
    pair.name = id;
    // readPng gives RGB; detection works on grey, so the channel order does not matter.
    pair.top = rig::readPng(paths.first, true);
    pair.bottom = rig::readPng(paths.second, true);
    pairs.push_back(pair);
  }
  if (pairs.empty()) throw rig::Error(directory + ": no top_<id>.png / bottom_<id>.png captures");
  return pairs;
}

int runCalibrate(int argc, char** argv) {
  rig::cli::Options options(
      "calibrate",
      "Calibrates the top-bottom rig of two dual-fisheye cameras from checkerboard captures and\n"
      "writes rig.yaml (OpenCV FileStorage, version 1). DIR holds pairs top_<id>.png and\n"
      "bottom_<id>.png (e.g. top_07.png, bottom_07.png): the two cameras' 2S x S dual-fisheye\n"
      "frames taken at the same moment. Show the board whole to each lens in several captures\n"
      "(centre, off-axis, near the rim), to both cameras at once, and upright in the overlap\n"
      "of a camera's two lenses (at its sides) so the rear lens can be fitted; boards cut by a\n"
      "lens rim are rejected for that lens. The square diagonally outside inner corner (0, 0)\n"
      "must be black and columns + rows odd (e.g. 9x6). Prints the quality report; refuses\n"
      "(non-zero exit, no file) with too few views or errors above the limits.");
  options.required("images", "DIR", "captures top_<id>.png / bottom_<id>.png")
      .required("board", "WxH", "inner corners, columns x rows (e.g. 9x6)")
      .required("square", "METRES", "square side")
      .required("out", "FILE", "rig.yaml to write (atomically)")
      .value("top-serial", "TEXT", "top camera serial number", "")
      .value("bottom-serial", "TEXT", "bottom camera serial number", "")
      .value("fov", "DEG", "nominal lens field of view (first guess)", "195")
      .value("max-rms", "PX", "refuse above this RMS reprojection error per lens", "1.0")
      .value("max-disparity", "PX", "refuse above this median |residual disparity|", "0.5")
      .value("min-views", "N", "whole-board views needed per lens", "3")
      .value("min-shared", "N", "captures with the board seen by both cameras", "3")
      .value("distortion-terms", "0..4", "Kannala-Brandt coefficients k1..k4 to fit", "2")
      .value("threads", "N", "worker threads", "2");
  if (!options.parse(argc, argv)) return 0;
  const rig::calibration::BoardSpec board =
      parseBoard(options.text("board"), options.positive("square"));
  rig::calibration::CalibrateOptions settings;
  settings.topSerial = options.text("top-serial");
  settings.bottomSerial = options.text("bottom-serial");
  settings.nominalFovDegrees = options.positive("fov");
  // A fisheye lens of a 360 camera covers 180-220 degrees; far outside, the lens guess (and
  // the adaptive threshold's window) stop making sense.
  if (settings.nominalFovDegrees < 90 || settings.nominalFovDegrees > 270) {
    throw UsageError("--fov must be 90..270 degrees");
  }
  settings.maxRmsPixels = options.positive("max-rms");
  settings.maxResidualDisparityPixels = options.positive("max-disparity");
  const long minViews = options.integer("min-views"), minShared = options.integer("min-shared");
  if (minViews < 1 || minViews > 1000) throw UsageError("--min-views must be 1..1000");
  if (minShared < 1 || minShared > 1000) throw UsageError("--min-shared must be 1..1000");
  settings.minViewsPerLens = static_cast<int>(minViews);
  settings.minSharedPairs = static_cast<int>(minShared);
  const long terms = options.integer("distortion-terms");
  if (terms < 0 || terms > 4) throw UsageError("--distortion-terms must be 0..4");
  settings.distortionTerms = static_cast<int>(terms);
  const long threads = options.integer("threads");
  if (threads < 1 || threads > 64) throw UsageError("--threads must be 1..64");
  settings.threads = static_cast<int>(threads);
  const auto pairs = readCaptures(options.text("images"));
  const rig::calibration::CalibrationResult result =
      rig::calibration::calibrateRig(pairs, board, settings);
  std::cout << result.report();
  rig::calibration::writeRigFile(options.text("out"), result.rig);
  std::cout << "rig calibrate: wrote " << options.text("out") << "\n";
  return 0;
}

}  // namespace

RIG_COMMAND("calibrate", "fit rig.yaml (lenses, rig pose, rectification) to checkerboard captures",
            runCalibrate);
