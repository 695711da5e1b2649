// Tests of Eq. 1-2 (angular disparity <-> depth) against brute-force triangulation.
#include "pipeline/core/stereo_geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "pipeline/core/equirect.h"

namespace rig {
namespace {

// Polar angle of a direction measured from +y.
double polar(const Eigen::Vector3d& d) {
  return std::acos(d.normalized().y());
}

// Midpoint triangulation of two rays c0 + s d0 and c1 + t d1 (least squares in s, t).
Eigen::Vector3d triangulate(const Eigen::Vector3d& c0, const Eigen::Vector3d& d0,
                            const Eigen::Vector3d& c1, const Eigen::Vector3d& d1) {
  Eigen::Matrix<double, 3, 2> a;
  a.col(0) = d0;
  a.col(1) = -d1;
  const Eigen::Vector2d st = a.colPivHouseholderQr().solve(c1 - c0);
  return 0.5 * ((c0 + st[0] * d0) + (c1 + st[1] * d1));
}

TEST(StereoGeometry, Eq2MatchesTriangulationOfRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-6, 6);
  const double b = 0.2;
  const Eigen::Vector3d top(0, 0, 0), bottom(0, b, 0);
  int tested = 0;
  while (tested < 2000) {
    const Eigen::Vector3d x(coord(rng), coord(rng), coord(rng));
    const Eigen::Vector3d dt = (x - top).normalized(), db = (x - bottom).normalized();
    const double thetaT = polar(dt), thetaB = polar(db);
    if (thetaT < 0.05 || thetaT > M_PI - 0.05 || x.norm() < 0.5) continue;  // poles: degenerate
    ++tested;
    const double delta = thetaB - thetaT;
    ASSERT_GT(delta, 0.0);
    const double expected = triangulate(top, dt, bottom, db).norm();
    EXPECT_NEAR(depthFromDisparity(thetaT, delta, b), expected, 1e-6 * expected);
    EXPECT_NEAR(disparityFromDepth(thetaT, x.norm(), b), delta, 1e-9);
  }
}

TEST(StereoGeometry, InvalidDisparityGivesInvalidDepth) {
  EXPECT_EQ(depthFromDisparity(1.0, 0.0, 0.2), 0.0);
  EXPECT_EQ(depthFromDisparity(1.0, -0.1, 0.2), 0.0);
  EXPECT_EQ(depthFromDisparity(1.0, 0.1, 0.0), 0.0);
}

TEST(StereoGeometry, RowDisparityMapRoundTrip) {
  cv::Mat depth(64, 128, CV_32F);
  cv::randu(depth, 0.5, 10.0);
  depth.at<float>(3, 4) = 0.f;
  const cv::Mat disparity = rowDisparityFromDepth(depth, 0.2);
  const cv::Mat back = depthFromRowDisparity(disparity, 0.2);
  EXPECT_EQ(back.at<float>(3, 4), 0.f);
  for (int v = 2; v < 62; ++v) {
    for (int u = 0; u < 128; ++u) {
      if (depth.at<float>(v, u) == 0.f) continue;
      ASSERT_NEAR(back.at<float>(v, u), depth.at<float>(v, u), 1e-3 * depth.at<float>(v, u));
    }
  }
  // A farther point has a smaller disparity; disparity is in rows and positive.
  EXPECT_GT(rowDisparityFromDepth(cv::Mat(2, 4, CV_32F, cv::Scalar(1.f)), 0.2).at<float>(1, 0),
            rowDisparityFromDepth(cv::Mat(2, 4, CV_32F, cv::Scalar(5.f)), 0.2).at<float>(1, 0));
}

}  // namespace
}  // namespace rig
