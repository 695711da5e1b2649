// The int8 requantization arithmetic of RN-Net, in one header: every kernel calls these.
//
// Rounding, as gemmlowp (fixedpoint/fixedpoint.h) and TFLite (kernels/internal/common.h)
// define it:
// - saturatingRoundingDoublingHighMul(a, b) = a * b / 2^31 rounded to nearest: the 64-bit
//   product gets a nudge of +2^30 (non-negative) or 1 - 2^30 (negative) and is divided with
//   truncation towards zero, so exact ties go towards +infinity (1.5 -> 2, -1.5 -> -1,
//   -0.5 -> 0); the only overflow, a = b = INT32_MIN, saturates to INT32_MAX.
// - roundingDivideByPOT(x, e) = x / 2^e rounded to nearest, ties away from zero (the remainder
//   is compared with a threshold that is one larger for negative x).
// - multiplyByQuantizedMultiplier(x, m, shift) = roundingDivideByPOT(srdhm(x * 2^max(shift,0),
//   m), max(-shift, 0)), i.e. x * m * 2^(shift - 31). One deliberate difference from TFLite:
//   the left shift saturates to the int32 range instead of overflowing (undefined behaviour in
//   C++), which only matters for multipliers >= 2^31 that our quantizer never produces.
// The SIMD kernels only accelerate the int32 accumulation; they call these same functions (or
// vector versions tested bit-exact against them), so every path rounds identically.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace rig::rnnet::fixed {

inline int32_t saturatingRoundingDoublingHighMul(int32_t a, int32_t b) {
  const bool overflow = a == b && a == std::numeric_limits<int32_t>::min();
  const int64_t ab = static_cast<int64_t>(a) * static_cast<int64_t>(b);
  const int64_t nudge = ab >= 0 ? (int64_t{1} << 30) : (1 - (int64_t{1} << 30));
  const auto high = static_cast<int32_t>((ab + nudge) / (int64_t{1} << 31));
  return overflow ? std::numeric_limits<int32_t>::max() : high;
}

// exponent in [0, 31].
inline int32_t roundingDivideByPOT(int32_t x, int exponent) {
  const int32_t mask = static_cast<int32_t>((int64_t{1} << exponent) - 1);
  const int32_t remainder = x & mask;
  const int32_t threshold = (mask >> 1) + (x < 0 ? 1 : 0);
  // Right shift of a negative int32 is arithmetic with GCC and Clang (and defined in C++20).
  return (x >> exponent) + (remainder > threshold ? 1 : 0);
}

inline int32_t saturatingLeftShift(int32_t x, int shift) {
  const int64_t shifted = static_cast<int64_t>(x) * (int64_t{1} << shift);
  return static_cast<int32_t>(std::clamp<int64_t>(shifted, std::numeric_limits<int32_t>::min(),
                                                  std::numeric_limits<int32_t>::max()));
}

// x * multiplier * 2^(shift - 31), multiplier in [2^30, 2^31) (or 0), shift in [-31, 30].
inline int32_t multiplyByQuantizedMultiplier(int32_t x, int32_t multiplier, int shift) {
  const int leftShift = shift > 0 ? shift : 0;
  const int rightShift = shift > 0 ? 0 : -shift;
  return roundingDivideByPOT(
      saturatingRoundingDoublingHighMul(saturatingLeftShift(x, leftShift), multiplier), rightShift);
}

// A positive real multiplier as multiplier * 2^(shift - 31) (TFLite's QuantizeMultiplier):
// frexp gives a mantissa in [0.5, 1), rounded to Q31; a mantissa that rounds up to 1.0 is
// renormalised; multipliers below 2^-31 become 0.
struct QuantizedMultiplier {
  int32_t multiplier = 0;
  int shift = 0;
};

inline QuantizedMultiplier quantizeMultiplier(double real) {
  if (!(real > 0)) return {};
  int shift = 0;
  const double mantissa = std::frexp(real, &shift);
  auto q = static_cast<int64_t>(std::llround(mantissa * static_cast<double>(int64_t{1} << 31)));
  if (q == (int64_t{1} << 31)) {
    q /= 2;
    ++shift;
  }
  if (shift < -31) return {};
  shift = std::min(shift, 30);
  return {static_cast<int32_t>(q), shift};
}

// Requantizes a convolution accumulator (bias already added) to a uint8 activation:
// zeroPoint + acc * M, clamped to [lo, 255] (lo = zeroPoint for a fused ReLU, else 0).
inline uint8_t requantize(int32_t acc, QuantizedMultiplier m, int32_t zeroPoint, int32_t lo) {
  const int32_t v = multiplyByQuantizedMultiplier(acc, m.multiplier, m.shift) + zeroPoint;
  return static_cast<uint8_t>(std::clamp(v, lo, int32_t{255}));
}

// Adding two uint8 tensors of different scales, as TFLite's quantized Add: both inputs are
// centred, shifted left by kAddLeftShift bits for headroom, rescaled to a common scale (twice
// the larger input scale) by multipliers < 1, summed, and rescaled to the output.
constexpr int kAddLeftShift = 20;

struct AddParams {
  int32_t zeroPoint1 = 0, zeroPoint2 = 0, outZeroPoint = 0;
  QuantizedMultiplier input1, input2, output;
  int32_t lo = 0;  // output clamp floor: outZeroPoint for a fused ReLU, else 0
};

inline AddParams makeAddParams(double scale1, int32_t zp1, double scale2, int32_t zp2,
                               double outScale, int32_t outZp, bool relu) {
  const double twiceMax = 2 * std::max(scale1, scale2);
  AddParams p;
  p.zeroPoint1 = zp1;
  p.zeroPoint2 = zp2;
  p.outZeroPoint = outZp;
  p.input1 = quantizeMultiplier(scale1 / twiceMax);
  p.input2 = quantizeMultiplier(scale2 / twiceMax);
  p.output = quantizeMultiplier(twiceMax / ((1 << kAddLeftShift) * outScale));
  p.lo = relu ? outZp : 0;
  return p;
}

inline uint8_t quantizedAdd(uint8_t a, uint8_t b, const AddParams& p) {
  const int32_t shifted1 = (static_cast<int32_t>(a) - p.zeroPoint1) * (1 << kAddLeftShift);
  const int32_t shifted2 = (static_cast<int32_t>(b) - p.zeroPoint2) * (1 << kAddLeftShift);
  const int32_t scaled1 =
      multiplyByQuantizedMultiplier(shifted1, p.input1.multiplier, p.input1.shift);
  const int32_t scaled2 =
      multiplyByQuantizedMultiplier(shifted2, p.input2.multiplier, p.input2.shift);
  const int32_t out =
      multiplyByQuantizedMultiplier(scaled1 + scaled2, p.output.multiplier, p.output.shift) +
      p.outZeroPoint;
  return static_cast<uint8_t>(std::clamp(out, p.lo, int32_t{255}));
}

// Float -> uint8 activation: x / scale rounded half away from zero (as std::lround, done with
// a truncation and an exact fraction test so it inlines), plus the zero point, clamped to
// [0, 255]. Non-finite inputs are clamped first (NaN becomes the zero point).
inline uint8_t quantizeValue(float x, float scale, int32_t zeroPoint) {
  double scaled = static_cast<double>(x) / scale;
  scaled = std::isnan(scaled) ? 0.0 : std::clamp(scaled, -1e6, 1e6);
  auto q = static_cast<int32_t>(scaled);  // towards zero
  const double fraction = scaled - q;     // exact for |scaled| <= 1e6
  q += fraction >= 0.5 ? 1 : fraction <= -0.5 ? -1 : 0;
  return static_cast<uint8_t>(std::clamp<int32_t>(q + zeroPoint, 0, 255));
}

}  // namespace rig::rnnet::fixed
