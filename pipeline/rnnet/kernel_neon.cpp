// ARM64 NEON int8 kernel: uint8 activations and int8 weights widened to int16, multiplied and
// accumulated into int32 with vmlal (exact), four output channels per pass over a row.
#include <arm_neon.h>

#include "pipeline/rnnet/int8_kernel.h"
#include "pipeline/rnnet/neon_requantize.h"

namespace rig::rnnet {

namespace {

constexpr int kAlign = 8;

void packNeon(const int8_t* w, int cout, int depth, PackedWeights& out) {
  out.cout = cout;
  out.depth = depth;
  out.paddedDepth = (depth + kAlign - 1) / kAlign * kAlign;
  out.wide.assign(static_cast<size_t>(cout) * out.paddedDepth, 0);
  out.rowSum.assign(cout, 0);
  for (int o = 0; o < cout; ++o)
    for (int k = 0; k < depth; ++k) {
      const int8_t v = w[static_cast<size_t>(o) * depth + k];
      out.wide[static_cast<size_t>(o) * out.paddedDepth + k] = v;
      out.rowSum[o] += v;
    }
}

inline int32x4_t multiplyAccumulate(int32x4_t sum, int16x8_t a, const int16_t* w) {
  const int16x8_t wv = vld1q_s16(w);
  sum = vmlal_s16(sum, vget_low_s16(a), vget_low_s16(wv));
  return vmlal_high_s16(sum, a, wv);
}

void gemmNeon(const uint8_t* a, int rows, const PackedWeights& w, int32_t* acc) {
  const int depth = w.paddedDepth;
  for (int r = 0; r < rows; ++r) {
    const uint8_t* row = a + static_cast<size_t>(r) * depth;
    int32_t* out = acc + static_cast<size_t>(r) * w.cout;
    int o = 0;
    for (; o + 4 <= w.cout; o += 4) {
      const int16_t* w0 = w.wide.data() + static_cast<size_t>(o) * depth;
      int32x4_t s0 = vdupq_n_s32(0), s1 = s0, s2 = s0, s3 = s0;
      for (int k = 0; k < depth; k += kAlign) {
        const int16x8_t av = vreinterpretq_s16_u16(vmovl_u8(vld1_u8(row + k)));
        s0 = multiplyAccumulate(s0, av, w0 + k);
        s1 = multiplyAccumulate(s1, av, w0 + depth + k);
        s2 = multiplyAccumulate(s2, av, w0 + 2 * depth + k);
        s3 = multiplyAccumulate(s3, av, w0 + 3 * depth + k);
      }
      out[o] = vaddvq_s32(s0);
      out[o + 1] = vaddvq_s32(s1);
      out[o + 2] = vaddvq_s32(s2);
      out[o + 3] = vaddvq_s32(s3);
    }
    for (; o < w.cout; ++o) {
      const int16_t* wo = w.wide.data() + static_cast<size_t>(o) * depth;
      int32x4_t s = vdupq_n_s32(0);
      for (int k = 0; k < depth; k += kAlign)
        s = multiplyAccumulate(s, vreinterpretq_s16_u16(vmovl_u8(vld1_u8(row + k))), wo + k);
      out[o] = vaddvq_s32(s);
    }
  }
}

}  // namespace

const Int8Kernel* neonKernel() {
  static const Int8Kernel kernel = {
      "neon", kAlign, packNeon, gemmNeon, nullptr, requantizeNeon, addReference};
  return &kernel;
}

}  // namespace rig::rnnet
