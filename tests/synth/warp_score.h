// Stereo warp score of a rendered rig pair, shared by the fast and the slow warp tests.
#pragma once

#include <algorithm>
#include <cmath>

#include "pipeline/core/color.h"
#include "pipeline/core/equirect.h"
#include "tools/synth/synth.h"

namespace rig::synth::testing {

// Bilinear sample of an 8-bit RGB equirect image, wrapping in longitude, clamped at the poles.
inline cv::Vec3d sampleWrapped(const cv::Mat& image, const Eigen::Vector2d& pixel) {
  const int w = image.cols, h = image.rows;
  const double x = pixel.x(), y = std::clamp(pixel.y(), 0.0, h - 1.0);
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int u, int v) {
    const cv::Vec3b p = image.at<cv::Vec3b>(std::clamp(v, 0, h - 1), ((u % w) + w) % w);
    return cv::Vec3d(p[0], p[1], p[2]);
  };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
         fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

struct WarpScore {
  double meanAbs = 0.0;  // 8-bit levels
  double visibleShare = 0.0;
};

inline WarpScore warpBottomOntoTop(const SynthResult& r, double baseline) {
  const cv::Mat top = linearToSrgb8(r.top.radiance, static_cast<float>(r.exposure));
  const cv::Mat bottom = linearToSrgb8(r.bottom.radiance, static_cast<float>(r.exposure));
  const Equirect grid = Equirect::of(top);
  const Eigen::Vector3d bottomCentre(0, baseline, 0);
  double sum = 0.0;
  long count = 0;
  for (int v = 0; v < grid.height; ++v) {
    for (int u = 0; u < grid.width; ++u) {
      const Eigen::Vector3d point = r.top.depth.at<float>(v, u) * grid.direction(u, v);
      const Eigen::Vector3d toPoint = point - bottomCentre;
      const double distance = toPoint.norm();
      // Visible from the bottom camera: its own ray towards the point stops there.
      const auto hit = r.scene->bvh.closestHit({bottomCentre, toPoint / distance}, 1e-6, 1e30);
      if (!hit || std::fabs(hit->distance - distance) > 0.02 * distance) continue;
      const cv::Vec3d warped = sampleWrapped(bottom, grid.pixel(toPoint));
      const cv::Vec3b reference = top.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) sum += std::fabs(warped[c] - reference[c]);
      count += 3;
    }
  }
  return {sum / count, count / 3.0 / (grid.width * grid.height)};
}

}  // namespace rig::synth::testing
