// ARM64 dot-product int8 kernel (ARMv8.2 SDOT, compiled with -march=armv8.2-a+dotprod and
// used only when getauxval(AT_HWCAP) has HWCAP_ASIMDDP). SDOT multiplies signed bytes, so
// activations enter as a - 128 (a XOR 0x80) and 128 * sum_k w[o][k] is added back: the sum
// is the same exact integer as the reference's.
#include <arm_neon.h>

#include "pipeline/rnnet/int8_kernel.h"
#include "pipeline/rnnet/neon_requantize.h"

namespace rig::rnnet {

namespace {

constexpr int kAlign = 16;

void packNeonDot(const int8_t* w, int cout, int depth, PackedWeights& out) {
  out.cout = cout;
  out.depth = depth;
  out.paddedDepth = (depth + kAlign - 1) / kAlign * kAlign;
  out.bytes.assign(static_cast<size_t>(cout) * out.paddedDepth, 0);
  out.rowSum.assign(cout, 0);
  for (int o = 0; o < cout; ++o)
    for (int k = 0; k < depth; ++k) {
      const int8_t v = w[static_cast<size_t>(o) * depth + k];
      out.bytes[static_cast<size_t>(o) * out.paddedDepth + k] = v;
      out.rowSum[o] += v;
    }
}

void gemmNeonDot(const uint8_t* a, int rows, const PackedWeights& w, int32_t* acc) {
  const int depth = w.paddedDepth;
  const uint8x16_t flip = vdupq_n_u8(0x80);
  for (int r = 0; r < rows; ++r) {
    const uint8_t* row = a + static_cast<size_t>(r) * depth;
    int32_t* out = acc + static_cast<size_t>(r) * w.cout;
    int o = 0;
    for (; o + 4 <= w.cout; o += 4) {
      const int8_t* w0 = w.bytes.data() + static_cast<size_t>(o) * depth;
      int32x4_t s0 = vdupq_n_s32(0), s1 = s0, s2 = s0, s3 = s0;
      for (int k = 0; k < depth; k += kAlign) {
        const int8x16_t av = vreinterpretq_s8_u8(veorq_u8(vld1q_u8(row + k), flip));
        s0 = vdotq_s32(s0, av, vld1q_s8(w0 + k));
        s1 = vdotq_s32(s1, av, vld1q_s8(w0 + depth + k));
        s2 = vdotq_s32(s2, av, vld1q_s8(w0 + 2 * depth + k));
        s3 = vdotq_s32(s3, av, vld1q_s8(w0 + 3 * depth + k));
      }
      out[o] = vaddvq_s32(s0) + 128 * w.rowSum[o];
      out[o + 1] = vaddvq_s32(s1) + 128 * w.rowSum[o + 1];
      out[o + 2] = vaddvq_s32(s2) + 128 * w.rowSum[o + 2];
      out[o + 3] = vaddvq_s32(s3) + 128 * w.rowSum[o + 3];
    }
    for (; o < w.cout; ++o) {
      const int8_t* wo = w.bytes.data() + static_cast<size_t>(o) * depth;
      int32x4_t s = vdupq_n_s32(0);
      for (int k = 0; k < depth; k += kAlign)
        s = vdotq_s32(s, vreinterpretq_s8_u8(veorq_u8(vld1q_u8(row + k), flip)), vld1q_s8(wo + k));
      out[o] = vaddvq_s32(s) + 128 * w.rowSum[o];
    }
  }
}

}  // namespace

const Int8Kernel* neonDotKernel() {
  static const Int8Kernel kernel = {
      "neondot", kAlign, packNeonDot, gemmNeonDot, nullptr, requantizeNeon, addReference};
  return &kernel;
}

}  // namespace rig::rnnet
