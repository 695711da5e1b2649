#include "pipeline/rnnet/neon_requantize.h"

#include <arm_neon.h>

#include "pipeline/rnnet/fixed_point.h"

namespace rig::rnnet {

namespace {

// fixed::multiplyByQuantizedMultiplier on four lanes, each with its own multiplier and shift.
inline int32x4_t multiplyByQuantizedMultiplier(int32x4_t x, int32x4_t multiplier, int32x4_t shift) {
  const int32x4_t zero = vdupq_n_s32(0);
  const int32x4_t left = vmaxq_s32(shift, zero);   // SQSHL by a positive amount: saturating
  const int32x4_t right = vminq_s32(shift, zero);  // SRSHL by a negative amount: x / 2^-right
  x = vqrdmulhq_s32(vqshlq_s32(x, left), multiplier);
  // SRSHL rounds ties up; roundingDivideByPOT rounds them away from zero, so negative lanes
  // (when they are shifted at all) go down by one first.
  const int32x4_t fixup = vshrq_n_s32(vandq_s32(x, right), 31);
  return vrshlq_s32(vqaddq_s32(x, fixup), right);
}

inline int32x4_t requantizeLanes(const int32_t* acc, const RequantTable& t, size_t c,
                                 int32x4_t zeroPoint, int32x4_t lo, int32x4_t hi) {
  int32x4_t x = vaddq_s32(vld1q_s32(acc), vld1q_s32(t.bias.data() + c));
  x = multiplyByQuantizedMultiplier(x, vld1q_s32(t.multiplier.data() + c),
                                    vld1q_s32(t.shift.data() + c));
  return vminq_s32(vmaxq_s32(vaddq_s32(x, zeroPoint), lo), hi);
}

}  // namespace

void requantizeNeon(const int32_t* acc, size_t count, const RequantTable& t, uint8_t* out) {
  const int32x4_t zeroPoint = vdupq_n_s32(t.zeroPoint);
  const int32x4_t lo = vdupq_n_s32(t.lo), hi = vdupq_n_s32(255);
  const size_t period = static_cast<size_t>(t.period);  // a multiple of 16
  size_t c = 0, i = 0;
  for (; i + 16 <= count; i += 16) {
    const int32x4_t v0 = requantizeLanes(acc + i, t, c, zeroPoint, lo, hi);
    const int32x4_t v1 = requantizeLanes(acc + i + 4, t, c + 4, zeroPoint, lo, hi);
    const int32x4_t v2 = requantizeLanes(acc + i + 8, t, c + 8, zeroPoint, lo, hi);
    const int32x4_t v3 = requantizeLanes(acc + i + 12, t, c + 12, zeroPoint, lo, hi);
    // Lanes are in [0, 255] already: plain narrowing.
    const int16x8_t low = vcombine_s16(vmovn_s32(v0), vmovn_s32(v1));
    const int16x8_t high = vcombine_s16(vmovn_s32(v2), vmovn_s32(v3));
    vst1q_u8(out + i, vcombine_u8(vqmovun_s16(low), vqmovun_s16(high)));
    c += 16;
    if (c == period) c = 0;
  }
  for (; i < count; ++i, ++c) {
    out[i] =
        fixed::requantize(acc[i] + t.bias[c], {t.multiplier[c], t.shift[c]}, t.zeroPoint, t.lo);
  }
}

}  // namespace rig::rnnet
