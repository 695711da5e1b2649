// Normals from a depth panorama by edge-aware one-sided differences.
#include "pipeline/core/depth_normals.h"

#include <cmath>
#include <vector>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"

namespace rig {

namespace {

using Vec = cv::Vec3f;

// Directions as tools/rnnet/geometry.py computes them (double, then rounded to float), so the
// two implementations agree to float rounding of the products.
std::vector<Vec> viewingDirections(int h, int w) {
  std::vector<Vec> dirs(static_cast<size_t>(h) * w);
  for (int y = 0; y < h; ++y) {
    const double phi = (y + 0.5) * (M_PI / h) - M_PI / 2;
    for (int x = 0; x < w; ++x) {
      const double lambda = (x + 0.5) * (2 * M_PI / w) - M_PI;
      dirs[static_cast<size_t>(y) * w + x] = Vec(
          static_cast<float>(std::cos(phi) * std::sin(lambda)), static_cast<float>(std::sin(phi)),
          static_cast<float>(std::cos(phi) * std::cos(lambda)));
    }
  }
  return dirs;
}

bool usable(float d) {
  return std::isfinite(d) && d > 0;
}

// The difference along one axis: towards the next neighbour when it is usable and its depth is
// not farther from the centre's than the previous one's (ties go to the next, as in Python).
bool difference(const Vec& p, float d, const Vec& prevP, float prevD, bool prevOk, const Vec& nextP,
                float nextD, bool nextOk, Vec& out) {
  if (!prevOk && !nextOk) return false;
  const bool useNext = nextOk && (!prevOk || std::fabs(nextD - d) <= std::fabs(d - prevD));
  out = useNext ? Vec(nextP - p) : Vec(p - prevP);
  return true;
}

}  // namespace

cv::Mat normalsFromDepth(const cv::Mat& depth) {
  if (depth.empty() || depth.type() != CV_32FC1) {
    throw Error("normals from depth: expects a non-empty one-channel float depth map");
  }
  requireEquirect(depth, "depth map");
  const int h = depth.rows, w = depth.cols;
  const auto dirs = viewingDirections(h, w);
  cv::Mat points(h, w, CV_32FC3);
  cv::Mat clean(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float d = depth.at<float>(y, x);
      const float dd = usable(d) ? d : 0.f;
      clean.at<float>(y, x) = dd;
      points.at<Vec>(y, x) = dd * dirs[static_cast<size_t>(y) * w + x];
    }
  cv::Mat normals(h, w, CV_32FC3, cv::Scalar::all(0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float d = clean.at<float>(y, x);
      if (!(d > 0)) continue;
      const Vec& p = points.at<Vec>(y, x);
      const int xl = (x + w - 1) % w, xr = (x + 1) % w;
      Vec du, dv;
      if (!difference(p, d, points.at<Vec>(y, xl), clean.at<float>(y, xl),
                      clean.at<float>(y, xl) > 0, points.at<Vec>(y, xr), clean.at<float>(y, xr),
                      clean.at<float>(y, xr) > 0, du))
        continue;
      const bool upOk = y > 0 && clean.at<float>(y - 1, x) > 0;
      const bool downOk = y + 1 < h && clean.at<float>(y + 1, x) > 0;
      const Vec zero(0, 0, 0);
      if (!difference(p, d, upOk ? points.at<Vec>(y - 1, x) : zero,
                      upOk ? clean.at<float>(y - 1, x) : 0.f, upOk,
                      downOk ? points.at<Vec>(y + 1, x) : zero,
                      downOk ? clean.at<float>(y + 1, x) : 0.f, downOk, dv))
        continue;
      Vec n = du.cross(dv);
      const float length = static_cast<float>(cv::norm(n));
      if (!(length > 1e-12f)) continue;
      n *= 1.f / length;
      if (n.dot(dirs[static_cast<size_t>(y) * w + x]) > 0) n = -n;
      normals.at<Vec>(y, x) = n;
    }
  }
  return normals;
}

}  // namespace rig
