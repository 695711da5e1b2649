// Diffuse irradiance from SH against direct cosine-weighted sums over the map.
#include "pipeline/envlight/sh_irradiance.h"

#include <cmath>

#include <gtest/gtest.h>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"

namespace rig::envlight {
namespace {

Eigen::Vector3d bruteForceIrradiance(const cv::Mat& map, const Eigen::Vector3d& n) {
  const Equirect grid = Equirect::of(map);
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (int v = 0; v < map.rows; ++v) {
    for (int u = 0; u < map.cols; ++u) {
      const double cosine = std::max(0.0, n.dot(grid.direction(u, v)));
      const cv::Vec3f l = map.at<cv::Vec3f>(v, u);
      e += Eigen::Vector3d(l[0], l[1], l[2]) * cosine * grid.texelSolidAngle(v);
    }
  }
  return e;
}

TEST(ShIrradiance, UniformLightGivesPiTimesRadiance) {
  const cv::Mat map(64, 128, CV_32FC3, cv::Scalar(0.5, 1.0, 2.0));
  const ShIrradiance sh = ShIrradiance::fromMap(map);
  for (const Eigen::Vector3d& n :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.6, -0.8, 0), Eigen::Vector3d(0, 1, 0)}) {
    const Eigen::Vector3f e = sh.irradiance(n);
    EXPECT_NEAR(e.x(), 0.5 * M_PI, 2e-3);
    EXPECT_NEAR(e.y(), 1.0 * M_PI, 4e-3);
    EXPECT_NEAR(e.z(), 2.0 * M_PI, 8e-3);
  }
}

TEST(ShIrradiance, MatchesCosineSumForSkyAndWindow) {
  // A bright sky from above (y down), a warm window on the +x side, a dim floor.
  cv::Mat map(32, 64, CV_32FC3);
  const Equirect grid = Equirect::of(map);
  for (int v = 0; v < 32; ++v) {
    for (int u = 0; u < 64; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      const float sky = static_cast<float>(std::max(0.0, -d.y()));
      const float window = d.x() > 0.8 ? 3.f : 0.f;
      map.at<cv::Vec3f>(v, u) = cv::Vec3f(sky + window + 0.05f, sky + 0.7f * window + 0.05f, sky);
    }
  }
  const ShIrradiance sh = ShIrradiance::fromMap(map);
  double scale = bruteForceIrradiance(map, {0, -1, 0}).maxCoeff();
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d n = grid.direction((i * 37) % 64, (i * 11) % 32);
    const Eigen::Vector3d expected = bruteForceIrradiance(map, n);
    const Eigen::Vector3d got = sh.irradiance(n).cast<double>();
    // Order 2 keeps the cosine lobe's energy to within ~5 % of the brightest irradiance.
    EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 0.08 * scale) << n.transpose();
  }
}

TEST(ShIrradiance, RejectsBadMaps) {
  EXPECT_THROW(ShIrradiance::fromMap(cv::Mat()), Error);
  EXPECT_THROW(ShIrradiance::fromMap(cv::Mat(10, 10, CV_32FC3)), Error);
  EXPECT_THROW(ShIrradiance::fromMap(cv::Mat(10, 20, CV_8UC3)), Error);
}

}  // namespace
}  // namespace rig::envlight
