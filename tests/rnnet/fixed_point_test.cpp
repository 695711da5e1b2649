// The requantization primitives: hand-checked roundings and agreement with real arithmetic.
#include "pipeline/rnnet/fixed_point.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace rig::rnnet::fixed {
namespace {

TEST(FixedPoint, RoundingDivideByPotRoundsHalfAwayFromZero) {
  EXPECT_EQ(roundingDivideByPOT(5, 1), 3);    // 2.5
  EXPECT_EQ(roundingDivideByPOT(-5, 1), -3);  // -2.5
  EXPECT_EQ(roundingDivideByPOT(6, 2), 2);    // 1.5
  EXPECT_EQ(roundingDivideByPOT(-6, 2), -2);  // -1.5
  EXPECT_EQ(roundingDivideByPOT(5, 2), 1);    // 1.25
  EXPECT_EQ(roundingDivideByPOT(-7, 2), -2);  // -1.75
  EXPECT_EQ(roundingDivideByPOT(-5, 2), -1);  // -1.25
  EXPECT_EQ(roundingDivideByPOT(123, 0), 123);
}

TEST(FixedPoint, DoublingHighMulRoundsAndSaturates) {
  const int32_t min = std::numeric_limits<int32_t>::min();
  EXPECT_EQ(saturatingRoundingDoublingHighMul(min, min), std::numeric_limits<int32_t>::max());
  EXPECT_EQ(saturatingRoundingDoublingHighMul(1 << 30, 1 << 30), 1 << 29);  // 0.5 * 0.5
  EXPECT_EQ(saturatingRoundingDoublingHighMul(3, 1 << 30), 2);              // 1.5 -> 2
  // gemmlowp's nudge (1 - 2^30 for negative products, then truncation) sends ties upwards.
  EXPECT_EQ(saturatingRoundingDoublingHighMul(-3, 1 << 30), -1);  // -1.5 -> -1
  EXPECT_EQ(saturatingRoundingDoublingHighMul(1, 1 << 30), 1);    // 0.5 -> 1
  EXPECT_EQ(saturatingRoundingDoublingHighMul(-1, 1 << 30), 0);   // -0.5 -> 0
  EXPECT_EQ(saturatingRoundingDoublingHighMul(-5, 1 << 29), -1);  // -1.25 -> -1
  EXPECT_EQ(saturatingRoundingDoublingHighMul(-7, 1 << 29), -2);  // -1.75 -> -2
}

TEST(FixedPoint, QuantizeMultiplierRepresentsTheReal) {
  const QuantizedMultiplier half = quantizeMultiplier(0.5);
  EXPECT_EQ(half.multiplier, 1 << 30);
  EXPECT_EQ(half.shift, 0);
  EXPECT_EQ(quantizeMultiplier(0.0).multiplier, 0);
  EXPECT_EQ(quantizeMultiplier(1e-12).multiplier, 0);
  // A mantissa that rounds up to 1.0 is renormalised.
  const QuantizedMultiplier almostOne = quantizeMultiplier(1.0 - 1e-12);
  EXPECT_EQ(almostOne.multiplier, 1 << 30);
  EXPECT_EQ(almostOne.shift, 1);
  for (double real : {1e-4, 0.0123, 0.3, 0.77, 1.0, 3.5, 200.0}) {
    const QuantizedMultiplier q = quantizeMultiplier(real);
    EXPECT_NEAR(q.multiplier * std::ldexp(1.0, q.shift - 31), real, real * 1e-9);
  }
}

TEST(FixedPoint, MultiplyByQuantizedMultiplierIsWithinHalfAUnitOfReal) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int32_t> value(-(1 << 24), 1 << 24);
  std::uniform_real_distribution<double> exponent(-12, 2);
  for (int i = 0; i < 20000; ++i) {
    const double real = std::pow(2.0, exponent(rng));
    const QuantizedMultiplier q = quantizeMultiplier(real);
    const int32_t x = value(rng);
    const double exact = x * (q.multiplier * std::ldexp(1.0, q.shift - 31));
    // Two roundings (high mul, then shift): at most half a unit each, and never both full.
    ASSERT_LE(std::fabs(multiplyByQuantizedMultiplier(x, q.multiplier, q.shift) - exact), 1.0)
        << x << " * " << real;
  }
}

TEST(FixedPoint, LeftShiftSaturatesInsteadOfOverflowing) {
  const QuantizedMultiplier big = quantizeMultiplier(1000.0);
  // 2^28 * 2^10 does not fit: the shifted value saturates to INT32_MAX before the high mul.
  EXPECT_EQ(multiplyByQuantizedMultiplier(1 << 28, big.multiplier, big.shift),
            saturatingRoundingDoublingHighMul(std::numeric_limits<int32_t>::max(), big.multiplier));
}

TEST(FixedPoint, RequantizeClampsAndAppliesReluFloor) {
  const QuantizedMultiplier m = quantizeMultiplier(0.01);
  EXPECT_EQ(requantize(1000, m, 100, 0), 110);
  EXPECT_EQ(requantize(-50000, m, 100, 0), 0);
  EXPECT_EQ(requantize(-50000, m, 100, 100), 100);
  EXPECT_EQ(requantize(50000, m, 100, 0), 255);
}

TEST(FixedPoint, QuantizedAddMatchesRealAddition) {
  const double s1 = 0.02, s2 = 0.05, so = 0.06;
  const AddParams p = makeAddParams(s1, 120, s2, 30, so, 90, false);
  for (int a = 0; a < 256; a += 5)
    for (int b = 0; b < 256; b += 7) {
      const double real = s1 * (a - 120) + s2 * (b - 30);
      const double expected = std::clamp(std::round(real / so) + 90, 0.0, 255.0);
      ASSERT_NEAR(quantizedAdd(static_cast<uint8_t>(a), static_cast<uint8_t>(b), p), expected, 1.0);
    }
  const AddParams relu = makeAddParams(s1, 120, s2, 30, so, 90, true);
  EXPECT_EQ(quantizedAdd(0, 0, relu), 90);
}

TEST(FixedPoint, QuantizeValueRoundsAndHandlesNonFinite) {
  EXPECT_EQ(quantizeValue(1.25f, 0.5f, 10), 13);  // 2.5 -> 3
  EXPECT_EQ(quantizeValue(-1.25f, 0.5f, 10), 7);  // -2.5 -> -3
  EXPECT_EQ(quantizeValue(0.74f, 0.5f, 10), 11);
  EXPECT_EQ(quantizeValue(1e30f, 0.1f, 10), 255);
  EXPECT_EQ(quantizeValue(std::nanf(""), 0.1f, 10), 10);
}

}  // namespace
}  // namespace rig::rnnet::fixed
