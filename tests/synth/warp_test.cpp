// rig synth stereo consistency: the bottom image warped through the ground-truth depth and the
// baseline reproduces the top image where the point is visible from both cameras.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "pipeline/core/color.h"
#include "pipeline/core/equirect.h"
#include "tests/synth/synth_fixture.h"

namespace rig::synth {
namespace {

// Bilinear sample of an 8-bit RGB equirect image, wrapping in longitude, clamped at the poles.
cv::Vec3d sampleWrapped(const cv::Mat& image, const Eigen::Vector2d& pixel) {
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

WarpScore warpBottomOntoTop(const SynthResult& r, double baseline) {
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

TEST(SynthWarp, BottomWarpedThroughDepthReproducesTop) {
  const SynthResult& r = testing::sharedScene();
  const WarpScore score = warpBottomOntoTop(r, testing::kBaseline);
  RecordProperty("mean_abs_error_8bit", std::to_string(score.meanAbs));
  std::cout << "warp mean abs error " << score.meanAbs << "/255 over " << score.visibleShare * 100
            << "% visible pixels\n";
  EXPECT_LT(score.meanAbs, 2.0);
  EXPECT_GT(score.visibleShare, 0.8);
}

TEST(SynthWarp, WrongBaselineIsDetected) {
  // The same warp with no baseline must be clearly worse, or the test above proves nothing.
  const SynthResult& r = testing::sharedScene();
  const WarpScore right = warpBottomOntoTop(r, testing::kBaseline);
  const WarpScore wrong = warpBottomOntoTop(r, 0.0);
  EXPECT_GT(wrong.meanAbs, 1.5 * right.meanAbs);
}

}  // namespace
}  // namespace rig::synth
