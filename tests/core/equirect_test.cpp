// Tests of the equirect pixel <-> direction conventions.
#include "pipeline/core/equirect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace rig {
namespace {

TEST(Equirect, CentreOfImageLooksForward) {
  const Equirect grid(1024, 512);
  // The forward direction (0, 0, 1) sits between the four middle pixels.
  const Eigen::Vector3d d = grid.direction(511.5, 255.5);
  EXPECT_NEAR(d.x(), 0.0, 1e-12);
  EXPECT_NEAR(d.y(), 0.0, 1e-12);
  EXPECT_NEAR(d.z(), 1.0, 1e-12);
  // Top rows look up (-y), left columns look backward-left.
  EXPECT_LT(grid.direction(100, 0).y(), -0.99);
  EXPECT_LT(grid.direction(0, 255.5).z(), -0.99);
  EXPECT_GT(grid.direction(767.5, 255.5).x(), 0.99);  // +90 degrees longitude is +x (right)
}

TEST(Equirect, PixelDirectionRoundTrip) {
  const Equirect grid(1024, 512);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uu(-0.5, 1023.49), vv(-0.49, 511.49);
  for (int i = 0; i < 10000; ++i) {
    const double u = uu(rng), v = vv(rng);
    const Eigen::Vector3d d = grid.direction(u, v);
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    const Eigen::Vector2d p = grid.pixel(d);
    ASSERT_NEAR(p.x(), u, 1e-6) << "v=" << v;
    ASSERT_NEAR(p.y(), v, 1e-6);
  }
}

TEST(Equirect, SolidAnglesSumToSphere) {
  const Equirect grid(128, 64);
  double total = 0;
  for (int v = 0; v < grid.height; ++v) total += grid.texelSolidAngle(v) * grid.width;
  EXPECT_NEAR(total, 4 * M_PI, 1e-9);
}

TEST(Equirect, MidRegionMatchesDesign) {
  const Equirect grid(1024, 512);
  EXPECT_EQ(grid.midBegin(), 72);
  EXPECT_EQ(grid.midEnd(), 440);
}

TEST(Equirect, RejectsNonEquirect) {
  EXPECT_THROW(requireEquirect(cv::Mat(10, 30, CV_8U), "x"), std::runtime_error);
  EXPECT_THROW(requireEquirect(cv::Mat(), "x"), std::runtime_error);
  EXPECT_NO_THROW(requireEquirect(cv::Mat(10, 20, CV_8U), "x"));
}

}  // namespace
}  // namespace rig
