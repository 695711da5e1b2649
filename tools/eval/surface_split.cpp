// Splitting a reflectance sMSE over the ground truth's surfaces.
#include "tools/eval/surface_split.h"

#include <array>
#include <cmath>

#include "pipeline/core/error.h"
#include "tools/eval/metrics.h"

namespace rig::eval {

namespace {

constexpr float kBlackBelow = 0.1f;      // truth's mean sRGB channel
constexpr float kLevelNormalY = 0.9f;    // |n_y| above: floor or ceiling
constexpr float kUprightNormalY = 0.2f;  // |n_y| below: wall
enum Surface { kBlack, kFloor, kCeiling, kWall, kOther, kSurfaces };
constexpr std::array<const char*, kSurfaces> kNames = {"black", "floor", "ceiling", "wall",
                                                       "other"};

Surface surfaceOf(const float* truth, const cv::Vec3f& normal) {
  if ((truth[0] + truth[1] + truth[2]) / 3.f < kBlackBelow) return kBlack;
  const bool hasNormal = normal != cv::Vec3f(0, 0, 0) && std::isfinite(normal[1]);
  if (!hasNormal) return kOther;
  const float up = normal[1] / static_cast<float>(cv::norm(normal));  // y points down
  if (up < -kLevelNormalY) return kFloor;
  if (up > kLevelNormalY) return kCeiling;
  if (std::fabs(up) < kUprightNormalY) return kWall;
  return kOther;
}

}  // namespace

std::vector<SurfaceError> reflectanceErrorBySurface(const cv::Mat& pred, const cv::Mat& gt,
                                                    const cv::Mat& gtNormals) {
  const double scale = reflectanceScale(pred, gt, Region::Full);  // checks pred against gt
  if (gtNormals.size() != gt.size() || gtNormals.type() != CV_32FC3) {
    throw Error(
        "reflectance by surface: the true normals must be a 3-channel float map of the "
        "reflectance's size");
  }
  if (gt.channels() != 3) throw Error("reflectance by surface: expected RGB reflectance");
  const cv::Mat p = reflectanceUnits(pred), g = reflectanceUnits(gt);
  std::array<double, kSurfaces> pixels{}, truthSum{}, predictionSum{}, squaredSum{};
  for (int v = 0; v < g.rows; ++v) {
    const float* pr = p.ptr<float>(v);
    const float* gr = g.ptr<float>(v);
    const auto* nr = gtNormals.ptr<cv::Vec3f>(v);
    for (int u = 0; u < g.cols; ++u) {
      const Surface surface = surfaceOf(gr + 3 * u, nr[u]);
      pixels[surface] += 1;
      for (int c = 0; c < 3; ++c) {
        const double scaled = scale * pr[3 * u + c];
        const double error = scaled - gr[3 * u + c];
        truthSum[surface] += gr[3 * u + c];
        predictionSum[surface] += scaled;
        squaredSum[surface] += error * error;
      }
    }
  }
  const double values = static_cast<double>(g.total()) * 3;
  std::vector<SurfaceError> split;
  for (int s = 0; s < kSurfaces; ++s) {
    SurfaceError entry;
    entry.surface = kNames[s];
    entry.share = pixels[s] / static_cast<double>(g.total());
    if (pixels[s] > 0) {
      entry.truthMean = truthSum[s] / (3 * pixels[s]);
      entry.predictionMean = predictionSum[s] / (3 * pixels[s]);
    }
    entry.contribution = squaredSum[s] / values;
    split.push_back(entry);
  }
  return split;
}

}  // namespace rig::eval
