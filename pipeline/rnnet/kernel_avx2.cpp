// AVX2 int8 kernel (x86-64): activations and weights widened to int16 and multiplied with
// vpmaddwd, which sums pairs into int32 exactly. (vpmaddubsw would be twice as fast but
// saturates u8*s8 pair sums to int16, so it cannot be bit-exact with the reference.)
// Compiled with -mavx2; only called when the CPU reports AVX2.
#include <immintrin.h>

#include <cstring>
#include <vector>

#include "pipeline/rnnet/int8_kernel.h"

namespace rig::rnnet {

namespace {

constexpr int kLanes = 8;

// Layout (int16): for each block of 8 output channels, for each pair of depths, 8 x 2 values.
void packAvx2(const int8_t* w, int cout, int depth, PackedWeights& out) {
  out.cout = cout;
  out.depth = depth;
  out.paddedDepth = (depth + 1) / 2 * 2;
  const int blocks = (cout + kLanes - 1) / kLanes;
  const int pairs = out.paddedDepth / 2;
  out.wide.assign(static_cast<size_t>(blocks) * pairs * kLanes * 2, 0);
  out.rowSum.assign(cout, 0);
  for (int o = 0; o < cout; ++o)
    for (int k = 0; k < depth; ++k) {
      const int8_t v = w[static_cast<size_t>(o) * depth + k];
      out.wide[((static_cast<size_t>(o / kLanes) * pairs + k / 2) * kLanes + o % kLanes) * 2 +
               k % 2] = v;
      out.rowSum[o] += v;
    }
}

template <int Rows, int Blocks>
inline void tile(const int16_t* a, const PackedWeights& w, int block0, int32_t* acc) {
  const int pairs = w.paddedDepth / 2;
  __m256i sum[Rows][Blocks];
  for (int r = 0; r < Rows; ++r)
    for (int b = 0; b < Blocks; ++b) sum[r][b] = _mm256_setzero_si256();
  const int16_t* base = w.wide.data() + static_cast<size_t>(block0) * pairs * 16;
  for (int p = 0; p < pairs; ++p) {
    __m256i wv[Blocks];
    for (int b = 0; b < Blocks; ++b)
      wv[b] = _mm256_loadu_si256(
          reinterpret_cast<const __m256i*>(base + (static_cast<size_t>(b) * pairs + p) * 16));
    for (int r = 0; r < Rows; ++r) {
      int32_t pair;
      std::memcpy(&pair, a + static_cast<size_t>(r) * w.paddedDepth + 2 * p, 4);
      const __m256i av = _mm256_set1_epi32(pair);
      for (int b = 0; b < Blocks; ++b)
        sum[r][b] = _mm256_add_epi32(sum[r][b], _mm256_madd_epi16(av, wv[b]));
    }
  }
  alignas(32) int32_t lanes[kLanes];
  for (int r = 0; r < Rows; ++r)
    for (int b = 0; b < Blocks; ++b) {
      const int o0 = (block0 + b) * kLanes;
      const int valid = w.cout - o0 < kLanes ? w.cout - o0 : kLanes;
      int32_t* dst = acc + static_cast<size_t>(r) * w.cout + o0;
      if (valid == kLanes) {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst), sum[r][b]);
      } else {
        _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), sum[r][b]);
        std::memcpy(dst, lanes, sizeof(int32_t) * valid);
      }
    }
}

template <int Rows>
inline void rowTile(const int16_t* a, const PackedWeights& w, int32_t* acc) {
  const int blocks = (w.cout + kLanes - 1) / kLanes;
  int b = 0;
  for (; b + 2 <= blocks; b += 2) tile<Rows, 2>(a, w, b, acc);
  if (b < blocks) tile<Rows, 1>(a, w, b, acc);
}

void gemmAvx2(const uint8_t* a, int rows, const PackedWeights& w, int32_t* acc) {
  thread_local std::vector<int16_t> wideA;
  const size_t count = static_cast<size_t>(rows) * w.paddedDepth;
  if (wideA.size() < count) wideA.resize(count);
  for (size_t i = 0; i < count; ++i) wideA[i] = a[i];
  constexpr int kRows = 4;
  int r = 0;
  for (; r + kRows <= rows; r += kRows)
    rowTile<kRows>(wideA.data() + static_cast<size_t>(r) * w.paddedDepth, w,
                   acc + static_cast<size_t>(r) * w.cout);
  for (; r < rows; ++r)
    rowTile<1>(wideA.data() + static_cast<size_t>(r) * w.paddedDepth, w,
               acc + static_cast<size_t>(r) * w.cout);
}

}  // namespace

const Int8Kernel* avx2Kernel() {
  static const Int8Kernel kernel = {
      "avx2", 2, packAvx2, gemmAvx2, nullptr, requantizeReference, addReference};
  return &kernel;
}

}  // namespace rig::rnnet
