// `rig synth` as a library: build a seeded room, light it, render the rig's views and ground
// truth, and write the output directory (layout in tools/synth/README.md).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "tools/synth/fisheye.h"
#include "tools/synth/lightmap.h"
#include "tools/synth/renderer.h"
#include "tools/synth/room_style.h"
#include "tools/synth/scene.h"

namespace rig::synth {

// A planar calibration board: inner corners columns x rows, square size in metres, pose of the
// board frame in the top camera frame (X_cam = R(rotation) * X_board + translation). Board
// frame: inner corner (i, j) at (i * square, j * square, 0), the printed side faces -z.
struct CheckerboardSpec {
  int columns = 9, rows = 6;
  double square = 0.05;
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation = Eigen::Vector3d(0, 0, 1.5);
};

struct FisheyeSpec {
  double fovDegrees = 195.0;
  int lensSize = 0;                  // S (frame 2S x S); 0 = the equirect height
  double centreJitter = 2.0;         // max lens centre offset from nominal, pixels
  double misalignmentDegrees = 0.5;  // max per-lens tilt
};

struct SynthOptions {
  uint32_t seed = 1;
  RoomStyle style = RoomStyle::Classic;
  bool specular = false;       // clear-coat reflections on the materials (applySpecularFinish)
  bool sun = false;            // sunlight through one window's direction (addSunThroughWindow)
  bool sunTallWindow = false;  // with sun: that window stretched to the room's height
  bool darkFloor = false;      // dark varnished planks (applyDarkFloor)
  int width = 1024, height = 512;
  double baseline = 0.2;
  std::optional<double> exposure;  // multiplier before sRGB encoding; default: automatic
  std::vector<Eigen::Vector3d> probes;
  int probeHeight = 0;  // 0 = image height
  std::optional<CheckerboardSpec> board;
  std::optional<FisheyeSpec> fisheye;
  Eigen::Vector3d bottomRotation = Eigen::Vector3d::Zero();  // rig misalignment, rotation vector
  int threads = 2;
  int supersample = 3;
  std::optional<LightMapSettings> lightMap;  // default: chosen from the image size
};

struct SynthResult {
  std::unique_ptr<Scene> scene;
  std::unique_ptr<LightMap> lightMap;
  LightMapSettings lightMapSettings;
  EquirectLayers top, bottom;  // bottom has no depth/normal
  std::vector<cv::Mat> probes;
  DualFisheye topLenses, bottomLenses;
  cv::Mat topFisheye, bottomFisheye;  // linear radiance, empty without --fisheye
  double exposure = 1.0;
  std::map<std::string, double> seconds;  // stage timings
};

// Light map settings scaled to the image size (coarser for small test images).
LightMapSettings defaultLightMapSettings(int height, int threads);

// Everything in memory. Throws rig::Error for a probe outside the room or inside an object,
// a camera or board that does not fit, and similar bad values.
SynthResult synthesize(const SynthOptions& options);

// Automatic exposure: the 90th percentile of the luminance maps to linear 0.604 (sRGB 0.8).
double autoExposure(const cv::Mat& radiance);

// Fails early (rig::Error naming the path) when `directory` could not be written: called before
// rendering so a bad --out costs nothing and leaves nothing behind.
void checkOutputDirectory(const std::string& directory);

// Writes the layout into `directory` via `directory`.partial and a rename, so the directory is
// complete or absent. An existing directory is replaced only if empty or a previous output.
void writeSynthOutput(const SynthResult& result, const SynthOptions& options,
                      const std::string& directory);

}  // namespace rig::synth
