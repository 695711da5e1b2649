// AVX-512 VNNI int8 kernel (x86-64): vpdpbusd multiplies uint8 activations by int8 weights
// and sums groups of four into int32 lanes exactly (no 16-bit saturation), 16 output
// channels per register. Compiled with -mavx512f -mavx512bw -mavx512vl -mavx512vnni; only
// called when the CPU reports those features.
#include <immintrin.h>

#include <cstring>

#include "pipeline/rnnet/int8_kernel.h"

namespace rig::rnnet {

namespace {

constexpr int kLanes = 16;

// Layout: for each block of 16 output channels, for each group of 4 depths, 16 x 4 bytes
// (channel-major within the group), i.e. exactly one zmm per (block, group).
void packVnni(const int8_t* w, int cout, int depth, PackedWeights& out) {
  out.cout = cout;
  out.depth = depth;
  out.paddedDepth = (depth + 3) / 4 * 4;
  const int blocks = (cout + kLanes - 1) / kLanes;
  const int groups = out.paddedDepth / 4;
  out.bytes.assign(static_cast<size_t>(blocks) * groups * kLanes * 4, 0);
  out.rowSum.assign(cout, 0);
  for (int o = 0; o < cout; ++o)
    for (int k = 0; k < depth; ++k) {
      const int8_t v = w[static_cast<size_t>(o) * depth + k];
      const size_t at = ((static_cast<size_t>(o / kLanes) * groups + k / 4) * kLanes + o % kLanes) * 4 + k % 4;
      out.bytes[at] = v;
      out.rowSum[o] += v;
    }
}

template <int Rows, int Blocks>
inline void tile(const uint8_t* a, const PackedWeights& w, int block0, int32_t* acc) {
  const int groups = w.paddedDepth / 4;
  __m512i sum[Rows][Blocks];
  for (int r = 0; r < Rows; ++r)
    for (int b = 0; b < Blocks; ++b) sum[r][b] = _mm512_setzero_si512();
  const int8_t* base = w.bytes.data() + static_cast<size_t>(block0) * groups * 64;
  for (int g = 0; g < groups; ++g) {
    __m512i wv[Blocks];
    for (int b = 0; b < Blocks; ++b)
      wv[b] = _mm512_loadu_si512(base + (static_cast<size_t>(b) * groups + g) * 64);
    for (int r = 0; r < Rows; ++r) {
      int32_t quad;
      std::memcpy(&quad, a + static_cast<size_t>(r) * w.paddedDepth + 4 * g, 4);
      const __m512i av = _mm512_set1_epi32(quad);
      for (int b = 0; b < Blocks; ++b) sum[r][b] = _mm512_dpbusd_epi32(sum[r][b], av, wv[b]);
    }
  }
  for (int r = 0; r < Rows; ++r)
    for (int b = 0; b < Blocks; ++b) {
      const int o0 = (block0 + b) * kLanes;
      const int valid = w.cout - o0 < kLanes ? w.cout - o0 : kLanes;
      const __mmask16 mask = static_cast<__mmask16>((1u << valid) - 1);
      _mm512_mask_storeu_epi32(acc + static_cast<size_t>(r) * w.cout + o0, mask, sum[r][b]);
    }
}

template <int Rows>
inline void rowTile(const uint8_t* a, const PackedWeights& w, int32_t* acc) {
  const int blocks = (w.cout + kLanes - 1) / kLanes;
  int b = 0;
  for (; b + 2 <= blocks; b += 2) tile<Rows, 2>(a, w, b, acc);
  if (b < blocks) tile<Rows, 1>(a, w, b, acc);
}

void gemmVnni(const uint8_t* a, int rows, const PackedWeights& w, int32_t* acc) {
  constexpr int kRows = 6;
  int r = 0;
  // With one block of channels there are registers for twice the rows.
  if (w.cout <= kLanes) {
    for (; r + 12 <= rows; r += 12)
      tile<12, 1>(a + static_cast<size_t>(r) * w.paddedDepth, w, 0,
                  acc + static_cast<size_t>(r) * w.cout);
  }
  for (; r + kRows <= rows; r += kRows)
    rowTile<kRows>(a + static_cast<size_t>(r) * w.paddedDepth, w, acc + static_cast<size_t>(r) * w.cout);
  for (; r < rows; ++r)
    rowTile<1>(a + static_cast<size_t>(r) * w.paddedDepth, w, acc + static_cast<size_t>(r) * w.cout);
}

}  // namespace

const Int8Kernel* avx512VnniKernel() {
  static const Int8Kernel kernel = {"avx512vnni", 4, packVnni, gemmVnni};
  return &kernel;
}

}  // namespace rig::rnnet
