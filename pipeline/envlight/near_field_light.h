// The near-field environment light: every valid capture pixel as a point light, and the
// illumination map it casts at any 3D point (reprojection, nearest-light z-buffer, nearest fill).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "pipeline/core/equirect.h"

namespace rig::envlight {

struct MapOptions {
  // A light also covers the texels its source pixel's footprint spans as seen from the map
  // point (when that is larger than one texel), instead of one texel. Fewer holes where the map
  // point is nearer the surface than the camera was.
  bool splat = false;
  // Cap on the splat footprint, in texels per side, so a light right next to the map point
  // cannot cost a whole map.
  int maxSplatTexels = 16;
};

// How the capture's pixels become lights.
struct CloudOptions {
  // Extra lights spanning each depth step of the capture: between neighbouring pixels (along
  // rows, columns and both diagonals) whose depths differ by more than `sheetDepthRatio`,
  // `sheetLightsPerEdge` (at most 16) lights evenly spaced on the segment joining them, each
  // channel the darker of the two pixels'. A map point off the camera centre sees behind
  // foreground edges, where the capture has no light; without the sheet the nearest fill
  // spreads into that gap whatever lands next to it, and farther light shows through it. The
  // ratio test alone also fires on surfaces seen at a grazing angle (a floor near the horizon
  // steps by more than 5 % per row of a 64-row cloud); there the sheet lights lie on the surface
  // and fill its sparse sampling in the darker colour. `sheetMaxRayAngleDegrees` < 90 keeps
  // only the steps whose segment runs within that angle of the camera ray (true occlusions).
  // The darker colour was measured best of darker, farther and a capped farther against
  // rendered shading: the farther side's colour makes a window or lamp behind an edge into a
  // wall of light (pipeline/shading/README.md, "Occlusion sheet"). Seen from the camera centre
  // a sheet light can cover the farther pixel of its edge, so maps there no longer repeat the
  // capture exactly. 0 = no sheet.
  int sheetLightsPerEdge = 0;
  float sheetDepthRatio = 1.05f;
  float sheetMaxRayAngleDegrees = 90.f;
};

// Built once per capture and reused for many maps: the point cloud is kept as flat arrays in
// capture order so the per-map pass reads memory linearly.
class NearFieldLight {
 public:
  // linearRgb: CV_32FC3 linear radiance of the top image; depth: CV_32F radial metres of the same
  // W = 2H size, 0 or non-finite = no light there. Throws rig::Error for mismatched sizes, a
  // non-2:1 image, or a depth map without a single valid pixel.
  NearFieldLight(const cv::Mat& linearRgb, const cv::Mat& depth, const CloudOptions& cloud = {});

  // Throws rig::Error unless `at` is finite, at least `minDistanceFromCamera` metres from the
  // camera centre and in free space: nearer the camera than the scene depth in its direction
  // (a point behind a wall sees the back of the wall, which the capture never saw).
  void requireProbePoint(const Eigen::Vector3d& at, double minDistanceFromCamera) const;

  // The illumination map (linear RGB, CV_32FC3, `size` must be W = 2H) at `at`. Checks `at` with
  // requireProbePoint(at, 0): the camera centre itself is allowed and reproduces the capture
  // (without an occlusion sheet). The check reads the capture's depth only, so a point just
  // behind a sheet light is still free space.
  // Every texel is filled; no NaN or inf is ever produced.
  cv::Mat illuminationMap(const Eigen::Vector3d& at, cv::Size size,
                          const MapOptions& options = {}) const;
  // The same into `map`, reusing its storage when it already has that size and type: with the
  // per-thread scratch buffers inside, repeated maps then allocate nothing.
  void illuminationMap(const Eigen::Vector3d& at, cv::Size size, cv::Mat& map,
                       const MapOptions& options = {}) const;

  // For every texel of a map, the index of the light it shows (after filling), CV_32S. The
  // building block of illuminationMap(), exposed for tests and for callers that want the
  // light positions rather than colours.
  cv::Mat nearestLightIndex(const Eigen::Vector3d& at, cv::Size size,
                            const MapOptions& options = {}) const;

  // All lights, the occlusion sheet's included (they follow the capture pixels' lights).
  size_t lightCount() const { return x_.size(); }
  size_t sheetLightCount() const { return x_.size() - captureLights_; }
  Eigen::Vector3f lightPosition(size_t i) const { return {x_[i], y_[i], z_[i]}; }
  Eigen::Vector3f lightColor(size_t i) const {
    return {colors_[i][0], colors_[i][1], colors_[i][2]};
  }
  const cv::Mat& depth() const { return depth_; }

 private:
  // Leaves, per texel of `size`, the z-buffer key of the light shown (after filling; light
  // index in the low 32 bits) in a per-thread buffer and returns it.
  const std::vector<uint64_t>& shownLights(const Eigen::Vector3d& at, cv::Size size,
                                           const MapOptions& options) const;

  // For each light, the light of the capture pixel right of / below it when both lie on one
  // surface (else kNoTexel): the splat footprint follows the surface's foreshortening.
  void linkSurfaceNeighbours(const std::vector<uint32_t>& lightAt);
  // Appends CloudOptions' occlusion sheet (after linkSurfaceNeighbours: sheet lights never
  // splat, they have no surface neighbours and are left out of the splat pass).
  void addOcclusionSheet(const CloudOptions& cloud, const std::vector<uint32_t>& lightAt);
  // Per capture pixel (row-major), the index of its light, or kNoTexel where it has no depth.
  std::vector<uint32_t> captureLightOfPixel() const;

  Equirect capture_;
  cv::Mat depth_;
  // Positions as a structure of arrays (the per-map pass vectorises over them), the metric size
  // of each light's source pixel (vertical, horizontal; for splats), and colours interleaved
  // (the final gather reads one light's three channels at once).
  std::vector<float> x_, y_, z_;
  std::vector<float> extentV_, extentH_;
  std::vector<cv::Vec3f> colors_;
  std::vector<uint32_t> rightOf_, downOf_;
  size_t captureLights_ = 0;  // lights [0, captureLights_) are capture pixels
};

// Validates the pair used to build a light and prints nothing: the same checks as the
// constructor, for commands that want to fail before heavy work.
void requireLightInputs(const cv::Mat& linearRgb, const cv::Mat& depth);

}  // namespace rig::envlight
