// The nearest-filled-texel fill: complete, seam- and pole-aware, close to the true nearest.
#include "pipeline/envlight/nearest_fill.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"

namespace rig::envlight {
namespace {

constexpr int kW = 64;
constexpr int kH = 32;

uint32_t at(int u, int v) {
  return static_cast<uint32_t>(v * kW + u);
}

double angleBetween(uint32_t a, uint32_t b) {
  const Equirect grid(kW, kH);
  const Eigen::Vector3d da = grid.direction(a % kW, a / kW);
  const Eigen::Vector3d db = grid.direction(b % kW, b / kW);
  return std::acos(std::clamp(da.dot(db), -1.0, 1.0));
}

TEST(NearestFill, SeedsKeepThemselvesAndNothingStaysEmpty) {
  std::vector<uint32_t> seed(kW * kH, kNoTexel);
  seed[at(5, 7)] = 1;
  seed[at(50, 20)] = 1;
  const std::vector<uint32_t> nearest = nearestFilledTexel(seed, kW, kH);
  for (uint32_t t = 0; t < nearest.size(); ++t) {
    ASSERT_TRUE(nearest[t] == at(5, 7) || nearest[t] == at(50, 20)) << "texel " << t;
  }
  EXPECT_EQ(nearest[at(5, 7)], at(5, 7));
  EXPECT_EQ(nearest[at(50, 20)], at(50, 20));
}

TEST(NearestFill, WrapsAcrossTheSeam) {
  std::vector<uint32_t> seed(kW * kH, kNoTexel);
  seed[at(0, 16)] = 1;   // just right of the seam
  seed[at(40, 16)] = 1;  // far from it
  const std::vector<uint32_t> nearest = nearestFilledTexel(seed, kW, kH);
  // Column 63 is one texel from column 0 across the seam, 23 from column 40.
  EXPECT_EQ(nearest[at(63, 16)], at(0, 16));
  EXPECT_EQ(nearest[at(60, 15)], at(0, 16));
  EXPECT_EQ(nearest[at(30, 16)], at(40, 16));
}

TEST(NearestFill, CrossesThePole) {
  std::vector<uint32_t> seed(kW * kH, kNoTexel);
  seed[at(0, 0)] = 1;   // next to the north pole
  seed[at(32, 6)] = 1;  // half a turn away, six rows down
  const std::vector<uint32_t> nearest = nearestFilledTexel(seed, kW, kH);
  // Texel (32, 0) is one row-width from (0, 0) over the pole, but 6 rows from (32, 6).
  EXPECT_EQ(nearest[at(32, 0)], at(0, 0));
  EXPECT_EQ(nearest[at(32, 5)], at(32, 6));
}

TEST(NearestFill, CloseToTheTrueNearestOnRandomSeeds) {
  std::mt19937 random(7);
  std::vector<uint32_t> seed(kW * kH, kNoTexel);
  std::vector<uint32_t> seeds;
  for (int k = 0; k < 40; ++k) {
    const uint32_t t = random() % seed.size();
    seed[t] = 1;
    seeds.push_back(t);
  }
  const std::vector<uint32_t> nearest = nearestFilledTexel(seed, kW, kH);
  const double texel = M_PI / kH;
  int exact = 0;
  for (uint32_t t = 0; t < nearest.size(); ++t) {
    double best = 10;
    for (uint32_t s : seeds) best = std::min(best, angleBetween(t, s));
    const double got = angleBetween(t, nearest[t]);
    ASSERT_NE(seed[nearest[t]], kNoTexel);
    EXPECT_LT(got, best + texel) << "texel " << t;
    exact += got <= best + 1e-9;
  }
  EXPECT_GT(exact, 0.97 * nearest.size());
}

TEST(NearestFill, RejectsSizeMismatch) {
  std::vector<uint32_t> seed(10, kNoTexel);
  EXPECT_THROW(nearestFilledTexel(seed, kW, kH), Error);
}

}  // namespace
}  // namespace rig::envlight
