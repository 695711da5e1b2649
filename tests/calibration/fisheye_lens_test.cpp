// Tests of the Kannala-Brandt lens model against synth's equidistant lens and itself.
#include "pipeline/lens/fisheye_lens.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "tools/synth/fisheye.h"

namespace rig::lens {
namespace {

constexpr double kPi = 3.14159265358979323846;

FisheyeLens fromSynth(const synth::FisheyeLens& s) {
  FisheyeLens lens;
  lens.fovDegrees = s.fovDegrees;
  lens.focal = s.focal;
  lens.centre = s.centre;
  lens.rotation = s.rotation;
  return lens;
}

Eigen::Vector3d randomDirection(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

TEST(FisheyeLens, WithoutDistortionItIsSynthsEquidistantLens) {
  const synth::DualFisheye rig = synth::makeDualFisheye(256, 195.0, {1.5, -2.0}, {-0.7, 0.9},
                                                        {0.01, -0.02, 0.005}, {-0.01, 0.015, 0.02});
  std::mt19937 rng(7);
  int imaged = 0;
  for (const synth::FisheyeLens* s : {&rig.front, &rig.rear}) {
    const FisheyeLens lens = fromSynth(*s);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d d = randomDirection(rng);
      const auto expected = s->project(d);
      const auto actual = lens.project(d);
      ASSERT_EQ(expected.has_value(), actual.has_value());
      if (!expected) continue;
      ++imaged;
      EXPECT_NEAR((*expected - *actual).norm(), 0.0, 1e-9);
    }
  }
  // 195 degrees: each lens sees about 56% of the sphere.
  EXPECT_GT(imaged, 2000);
}

TEST(FisheyeLens, DistortedProjectionRoundTripsBeyond180Degrees) {
  FisheyeLens lens;
  lens.fovDegrees = 200.0;
  lens.focal = 120.0;
  lens.centre = {130.2, 126.7};
  lens.distortion = {0.02, -0.004, 0.0005, -0.00002};
  lens.rotation = Eigen::AngleAxisd(0.03, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  std::mt19937 rng(11);
  double worst = 0.0;
  int beyondHalfSphere = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d d = randomDirection(rng);
    const auto pixel = lens.project(d);
    if (!pixel) continue;
    const auto back = lens.unproject(*pixel);
    ASSERT_TRUE(back.has_value());
    worst = std::max(worst, (*back - d).norm());
    if ((lens.rotation.transpose() * d).z() < 0) ++beyondHalfSphere;
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(beyondHalfSphere, 0);
}

TEST(FisheyeLens, PolarAngleInvertsRadiusAndRefusesOutsideTheCircle) {
  FisheyeLens lens;
  lens.fovDegrees = 195.0;
  lens.focal = 100.0;
  lens.distortion = {-0.01, 0.001, 0.0, 0.0};
  const double rim = lens.radius(195.0 * kPi / 360.0);
  for (double theta = 0.0; theta <= 195.0 * kPi / 360.0; theta += 0.05) {
    const auto back = lens.polarAngle(lens.radius(theta));
    ASSERT_TRUE(back.has_value());
    EXPECT_NEAR(*back, theta, 1e-10);
  }
  EXPECT_FALSE(lens.polarAngle(rim * 1.01).has_value());
  EXPECT_FALSE(lens.unproject(lens.centre + Eigen::Vector2d(rim * 1.01, 0.0)).has_value());
}

TEST(FisheyeLens, NonMonotonicDistortionIsNotInverted) {
  FisheyeLens lens;
  lens.fovDegrees = 195.0;
  lens.focal = 100.0;
  lens.distortion = {-0.3, 0.0, 0.0, 0.0};  // r(theta) turns back before the rim
  const double peakTheta = std::sqrt(1.0 / 0.9);
  ASSERT_LT(peakTheta, 195.0 * kPi / 360.0);
  const double beyondPeak = lens.radius(peakTheta) * 1.001;
  EXPECT_FALSE(lens.polarAngle(beyondPeak).has_value());
}

}  // namespace
}  // namespace rig::lens
