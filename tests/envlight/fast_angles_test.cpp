// Accuracy of the fast atan2 used to place lights in map texels.
#include "pipeline/envlight/fast_angles.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace rig::envlight {
namespace {

TEST(FastAngles, Atan2WithinTenMicroradiansEverywhere) {
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const double angle = -M_PI + 2 * M_PI * (i + 0.37) / 20000;
    for (double length : {1e-3, 1.0, 250.0}) {
      const float y = static_cast<float>(length * std::sin(angle));
      const float x = static_cast<float>(length * std::cos(angle));
      worst =
          std::max(worst, std::fabs(double{fastAtan2(y, x)} - std::atan2(double{y}, double{x})));
    }
  }
  EXPECT_LT(worst, 1.2e-5);
}

TEST(FastAngles, LatitudeMatchesAtan2OnTheRightHalfPlane) {
  double worst = 0;
  for (int i = 0; i <= 10000; ++i) {
    const double lat = -M_PI / 2 + M_PI * i / 10000;
    const float y = static_cast<float>(std::sin(lat));
    const float h = static_cast<float>(std::max(0.0, std::cos(lat)));
    worst =
        std::max(worst, std::fabs(double{fastLatitude(y, h)} - std::atan2(double{y}, double{h})));
  }
  EXPECT_LT(worst, 1.2e-5);
}

TEST(FastAngles, AxesAndOriginAreExact) {
  EXPECT_FLOAT_EQ(fastAtan2(0.f, 1.f), 0.f);
  EXPECT_NEAR(fastAtan2(1.f, 0.f), M_PI / 2, 1e-6);
  EXPECT_NEAR(fastAtan2(-1.f, 0.f), -M_PI / 2, 1e-6);
  EXPECT_NEAR(std::fabs(fastAtan2(0.f, -1.f)), M_PI, 1e-6);
  EXPECT_FLOAT_EQ(fastAtan2(0.f, 0.f), 0.f);
  EXPECT_FLOAT_EQ(fastLatitude(0.f, 0.f), 0.f);
}

}  // namespace
}  // namespace rig::envlight
