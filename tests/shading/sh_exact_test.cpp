// SH and exact shading sums against the closed form for linear radiance, and their normalisation.
#include <cmath>

#include <gtest/gtest.h>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/shading/exact_shading.h"
#include "pipeline/shading/sh_lighting.h"

namespace rig::shading {
namespace {

// L(w) = a + b (w . k): E(n) = pi a + (2 pi / 3) b (n . k), so shading = a + (2/3) b (n . k).
cv::Mat linearRadiance(cv::Size size, const Eigen::Vector3d& k, const cv::Vec3f& a,
                       const cv::Vec3f& b) {
  const Equirect grid(size.width, size.height);
  cv::Mat map(size, CV_32FC3);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      map.at<cv::Vec3f>(v, u) = a + b * static_cast<float>(grid.direction(u, v).dot(k));
    }
  }
  return map;
}

TEST(ShadingSums, MatchTheClosedFormForLinearRadiance) {
  const Eigen::Vector3d k = Eigen::Vector3d(0.3, -0.8, 0.5).normalized();
  const cv::Vec3f a(1.f, 2.f, 0.5f), b(0.5f, -1.5f, 0.25f);
  const cv::Mat map = linearRadiance(cv::Size(128, 64), k, a, b);
  const CosineSum exact(map.size());
  const ShProjector projector(map.size());
  const ShRadiance sh = projector.project(map);
  for (const Eigen::Vector3f& n : {Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0, -1, 0),
                                   Eigen::Vector3f(0.6f, 0.f, -0.8f), Eigen::Vector3f(0, 0, 1)}) {
    const float nk = n.cast<double>().dot(k);
    const Eigen::Vector3f expected(a[0] + 2.f / 3.f * b[0] * nk, a[1] + 2.f / 3.f * b[1] * nk,
                                   a[2] + 2.f / 3.f * b[2] * nk);
    const Eigen::Vector3f fromSum = exact.shading(map, n);
    const Eigen::Vector3f fromSh = shShading(sh, n);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(fromSum[c], expected[c], 0.01 * std::fabs(expected[c]) + 1e-3) << c;
      EXPECT_NEAR(fromSh[c], expected[c], 0.01 * std::fabs(expected[c]) + 1e-3) << c;
    }
  }
}

TEST(ShadingSums, PointLikeSourceFollowsTheCosine) {
  // One bright texel row band near the zenith (-y): shading falls with the cosine to it and is
  // zero facing away; SH smooths it but keeps the order.
  cv::Mat map(64, 128, CV_32FC3, cv::Scalar::all(0));
  map.row(2).setTo(cv::Scalar(10, 10, 10));
  const CosineSum exact(map.size());
  const float up = exact.shading(map, Eigen::Vector3f(0, -1, 0))[0];
  const float side = exact.shading(map, Eigen::Vector3f(1, 0, 0))[0];
  const float down = exact.shading(map, Eigen::Vector3f(0, 1, 0))[0];
  EXPECT_GT(up, 5 * side);
  EXPECT_EQ(down, 0.f);
  const ShRadiance sh = ShProjector(map.size()).project(map);
  EXPECT_GT(shShading(sh, Eigen::Vector3f(0, -1, 0))[0],
            shShading(sh, Eigen::Vector3f(1, 0, 0))[0]);
  EXPECT_NEAR(shShading(sh, Eigen::Vector3f(0, -1, 0))[0], up, 0.1 * up);
}

TEST(ShadingSums, RejectWrongSizes) {
  EXPECT_THROW(CosineSum(cv::Size(64, 64)), Error);
  EXPECT_THROW(ShProjector(cv::Size(10, 4)), Error);
  const CosineSum exact(cv::Size(64, 32));
  EXPECT_THROW(
      exact.shading(cv::Mat(16, 32, CV_32FC3, cv::Scalar::all(1)), Eigen::Vector3f(0, 0, 1)),
      Error);
}

}  // namespace
}  // namespace rig::shading
