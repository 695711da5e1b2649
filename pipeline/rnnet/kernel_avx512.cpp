// AVX-512 VNNI int8 kernel (x86-64): vpdpbusd multiplies uint8 activations by int8 weights
// and sums groups of four into int32 lanes exactly (no 16-bit saturation), 16 output
// channels per register; it reads convolution patches in place (no im2col copy) and
// requantizes 16 lanes at a time with the fixed_point.h arithmetic. Compiled with
// -mavx512f -mavx512bw -mavx512vl -mavx512vnni; only called when the CPU reports those.
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_*() values, which trips a false
// -Wmaybe-uninitialized (-Wuninitialized with sanitizers) inside its own headers (GCC bug 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>

#include <cstring>

#include "pipeline/rnnet/fixed_point.h"

#include "pipeline/rnnet/int8_kernel.h"

namespace rig::rnnet {

namespace {

constexpr int kLanes = 16;

// Layout: for each block of 16 output channels, for each group of 4 depths, 16 x 4 bytes
// (channel-major within the group), i.e. exactly one zmm per (block, group).
// With at most 8 (or 4) output channels, 2 (or 4) pixels share a register: lane l holds
// channel l % lanesPerPixel, so the 16 lanes are not mostly idle for the narrow full-size
// layers and the 3-channel heads.
void packVnni(const int8_t* w, int cout, int depth, PackedWeights& out) {
  out.cout = cout;
  out.depth = depth;
  out.paddedDepth = (depth + 3) / 4 * 4;
  out.lanesPerPixel = cout <= 4 ? 4 : cout <= 8 ? 8 : 0;
  const int blocks = (cout + kLanes - 1) / kLanes;
  const int groups = out.paddedDepth / 4;
  const size_t pairedBytes =
      out.lanesPerPixel == 8 ? static_cast<size_t>((groups + 1) / 2) * 64 : 0;
  out.bytes.assign(static_cast<size_t>(blocks) * groups * kLanes * 4 + pairedBytes, 0);
  out.rowSum.assign(cout, 0);
  for (int o = 0; o < cout; ++o)
    for (int k = 0; k < depth; ++k) {
      const int8_t v = w[static_cast<size_t>(o) * depth + k];
      out.rowSum[o] += v;
      if (out.lanesPerPixel) {
        for (int lane = o; lane < kLanes; lane += out.lanesPerPixel)
          out.bytes[((static_cast<size_t>(k / 4)) * kLanes + lane) * 4 + k % 4] = v;
        if (out.lanesPerPixel == 8) {
          // Second layout, after the first: pairs of groups (2t, 2t + 1) per 64 bytes, lane
          // 2c + (g % 2) holding channel c of group g (see pairedTile).
          const size_t pairedBase = static_cast<size_t>(groups) * 64;
          const int g = k / 4;
          out.bytes[pairedBase + (static_cast<size_t>(g / 2) * kLanes + 2 * o + g % 2) * 4 +
                    k % 4] = v;
        }
        continue;
      }
      const size_t at =
          ((static_cast<size_t>(o / kLanes) * groups + k / 4) * kLanes + o % kLanes) * 4 + k % 4;
      out.bytes[at] = v;
    }
}

// Where the depth of pixel p lives: kRows runs of `run` bytes (run % 4 == 0).
struct PatchSource {
  const uint8_t* base;
  size_t pixelStride, rowStride;
  int kRows, run;
};

template <int Rows, int Blocks>
inline void tile(const PatchSource& src, int pixel0, const PackedWeights& w, int block0,
                 int32_t* acc) {
  const int groups = w.paddedDepth / 4, groupsPerRun = src.run / 4;
  __m512i sum[Rows][Blocks];
  for (int r = 0; r < Rows; ++r)
    for (int b = 0; b < Blocks; ++b) sum[r][b] = _mm512_setzero_si512();
  const int8_t* weights = w.bytes.data() + static_cast<size_t>(block0) * groups * 64;
  const uint8_t* pixel = src.base + static_cast<size_t>(pixel0) * src.pixelStride;
  int g = 0;
  for (int kr = 0; kr < src.kRows; ++kr) {
    const uint8_t* run = pixel + kr * src.rowStride;
    for (int j = 0; j < groupsPerRun; ++j, ++g) {
      __m512i wv[Blocks];
      for (int b = 0; b < Blocks; ++b)
        wv[b] = _mm512_loadu_si512(weights + (static_cast<size_t>(b) * groups + g) * 64);
      for (int r = 0; r < Rows; ++r) {
        int32_t quad;
        std::memcpy(&quad, run + r * src.pixelStride + 4 * j, 4);
        const __m512i av = _mm512_set1_epi32(quad);
        for (int b = 0; b < Blocks; ++b) sum[r][b] = _mm512_dpbusd_epi32(sum[r][b], av, wv[b]);
      }
    }
  }
  for (int r = 0; r < Rows; ++r)
    for (int b = 0; b < Blocks; ++b) {
      const int o0 = (block0 + b) * kLanes;
      const int valid = w.cout - o0 < kLanes ? w.cout - o0 : kLanes;
      const __mmask16 mask = static_cast<__mmask16>((1u << valid) - 1);
      _mm512_mask_storeu_epi32(acc + static_cast<size_t>(pixel0 + r) * w.cout + o0, mask,
                               sum[r][b]);
    }
}

template <int Rows>
inline void rowTile(const PatchSource& src, int pixel0, const PackedWeights& w, int32_t* acc) {
  const int blocks = (w.cout + kLanes - 1) / kLanes;
  int b = 0;
  for (; b + 2 <= blocks; b += 2) tile<Rows, 2>(src, pixel0, w, b, acc);
  if (b < blocks) tile<Rows, 1>(src, pixel0, w, b, acc);
}

// Vectors of `Rows` x (16 / lanesPerPixel) pixels; `valid` pixels are real (the rest of the
// last vector is neither read nor stored).
template <int Rows>
inline void sharedTile(const PatchSource& src, int pixel0, int valid, const PackedWeights& w,
                       int32_t* acc) {
  const int lanes = w.lanesPerPixel, perVector = kLanes / lanes;
  const int groupsPerRun = src.run / 4;
  __m512i sum[Rows];
  for (int r = 0; r < Rows; ++r) sum[r] = _mm512_setzero_si512();
  const uint8_t* pixel = src.base + static_cast<size_t>(pixel0) * src.pixelStride;
  const __mmask16 laneGroup = static_cast<__mmask16>((1u << lanes) - 1);
  // When the pixels of one vector lie within 64 bytes (narrow inputs), one masked load and
  // one permute place each pixel's four bytes in its lanes; otherwise one broadcast each.
  const bool gather = src.pixelStride % 4 == 0 && (perVector - 1) * src.pixelStride + 4 <= 64 &&
                      valid == Rows * perVector;
  const int stepDwords = static_cast<int>(src.pixelStride / 4);
  const int dwordsToLoad = gather ? (perVector - 1) * stepDwords + 1 : 1;  // <= 16 when gathering
  const __mmask16 loadMask = static_cast<__mmask16>((1u << dwordsToLoad) - 1);
  alignas(64) int32_t index[kLanes];
  for (int l = 0; l < kLanes; ++l) index[l] = (l / lanes) * stepDwords;
  const __m512i lanesToDwords = _mm512_load_si512(index);
  int g = 0;
  for (int kr = 0; kr < src.kRows; ++kr) {
    const uint8_t* run = pixel + kr * src.rowStride;
    for (int j = 0; j < groupsPerRun; ++j, ++g) {
      const __m512i wv = _mm512_loadu_si512(w.bytes.data() + static_cast<size_t>(g) * 64);
      for (int r = 0; r < Rows; ++r) {
        const uint8_t* at = run + static_cast<size_t>(r * perVector) * src.pixelStride + 4 * j;
        __m512i av;
        if (gather) {
          av = _mm512_permutexvar_epi32(lanesToDwords, _mm512_maskz_loadu_epi32(loadMask, at));
        } else {
          int32_t quad;
          std::memcpy(&quad, at, 4);
          av = _mm512_set1_epi32(quad);
          for (int q = 1; q < perVector && r * perVector + q < valid; ++q) {
            std::memcpy(&quad, at + static_cast<size_t>(q) * src.pixelStride, 4);
            av = _mm512_mask_set1_epi32(av, static_cast<__mmask16>(laneGroup << (q * lanes)), quad);
          }
        }
        sum[r] = _mm512_dpbusd_epi32(sum[r], av, wv);
      }
    }
  }
  // Lanes l with l % lanes < cout of the first `valid` pixels, packed contiguously.
  __mmask16 keep = 0;
  for (int l = 0; l < kLanes; ++l)
    if (l % lanes < w.cout) keep = static_cast<__mmask16>(keep | (1u << l));
  for (int r = 0; r < Rows; ++r) {
    const int first = r * perVector;
    if (first >= valid) break;
    const int count = valid - first < perVector ? valid - first : perVector;
    const __mmask16 mask = static_cast<__mmask16>(keep & ((1u << (count * lanes)) - 1));
    _mm512_mask_compressstoreu_epi32(acc + static_cast<size_t>(pixel0 + first) * w.cout, mask,
                                     sum[r]);
  }
}

// 5-8 output channels and runs of whole 8-byte pairs of groups: one pixel per register,
// lanes 2c and 2c + 1 summing channel c over even and odd groups, so the eight bytes of a
// pair of groups enter with a single 64-bit broadcast (no lane shuffling); the two halves
// of each channel are added at the end.
template <int Rows>
inline void pairedTile(const PatchSource& src, int pixel0, int valid, const PackedWeights& w,
                       int32_t* acc) {
  const int pairsPerRun = src.run / 8;
  const int groups = w.paddedDepth / 4;
  const int8_t* paired = w.bytes.data() + static_cast<size_t>(groups) * 64;
  __m512i sum[Rows];
  for (int r = 0; r < Rows; ++r) sum[r] = _mm512_setzero_si512();
  const uint8_t* pixel = src.base + static_cast<size_t>(pixel0) * src.pixelStride;
  int t = 0;
  for (int kr = 0; kr < src.kRows; ++kr) {
    const uint8_t* run = pixel + kr * src.rowStride;
    for (int j = 0; j < pairsPerRun; ++j, ++t) {
      const __m512i wv = _mm512_loadu_si512(paired + static_cast<size_t>(t) * 64);
      for (int r = 0; r < Rows; ++r) {
        int64_t eight;
        std::memcpy(&eight, run + static_cast<size_t>(r) * src.pixelStride + 8 * j, 8);
        sum[r] = _mm512_dpbusd_epi32(sum[r], _mm512_set1_epi64(eight), wv);
      }
    }
  }
  const __mmask16 keep = static_cast<__mmask16>(0x5555u & ((1u << (2 * w.cout)) - 1));
  for (int r = 0; r < Rows && r < valid; ++r) {
    const __m512i total = _mm512_add_epi32(sum[r], _mm512_srli_epi64(sum[r], 32));
    _mm512_mask_compressstoreu_epi32(acc + static_cast<size_t>(pixel0 + r) * w.cout, keep, total);
  }
}

void runShared(const PatchSource& src, int pixels, const PackedWeights& w, int32_t* acc) {
  if (w.lanesPerPixel == 8 && src.run % 8 == 0) {
    constexpr int kPairedRows = 12;
    int p = 0;
    for (; p + kPairedRows <= pixels; p += kPairedRows)
      pairedTile<kPairedRows>(src, p, kPairedRows, w, acc);
    for (; p < pixels; ++p) pairedTile<1>(src, p, 1, w, acc);
    return;
  }
  constexpr int kRows = 12;
  const int perVector = kLanes / w.lanesPerPixel;
  int p = 0;
  for (; p + kRows * perVector <= pixels; p += kRows * perVector)
    sharedTile<kRows>(src, p, kRows * perVector, w, acc);
  for (; p < pixels; p += perVector)
    sharedTile<1>(src, p, pixels - p < perVector ? pixels - p : perVector, w, acc);
}

void run(const PatchSource& src, int pixels, const PackedWeights& w, int32_t* acc) {
  if (w.lanesPerPixel) {
    runShared(src, pixels, w, acc);
    return;
  }
  int p = 0;
  // With one block of channels there are registers for twice the pixels.
  if (w.cout <= kLanes)
    for (; p + 12 <= pixels; p += 12) tile<12, 1>(src, p, w, 0, acc);
  for (; p + 6 <= pixels; p += 6) rowTile<6>(src, p, w, acc);
  for (; p < pixels; ++p) rowTile<1>(src, p, w, acc);
}

void gemmVnni(const uint8_t* a, int rows, const PackedWeights& w, int32_t* acc) {
  run({a, static_cast<size_t>(w.paddedDepth), 0, 1, w.paddedDepth}, rows, w, acc);
}

void gemmPatchesVnni(const uint8_t* base, int pixels, size_t pixelStride, size_t rowStride,
                     int kRows, int runBytes, const PackedWeights& w, int32_t* acc) {
  run({base, pixelStride, rowStride, kRows, runBytes}, pixels, w, acc);
}

// fixed::saturatingRoundingDoublingHighMul on 16 lanes, for multipliers in [0, 2^31) (the
// only ones quantizeMultiplier makes, so the INT32_MIN * INT32_MIN overflow cannot occur).
inline __m512i doublingHighMul(__m512i a, __m512i b) {
  const __m512i zero = _mm512_setzero_si512();
  const __m512i positiveNudge = _mm512_set1_epi64(int64_t{1} << 30);
  const __m512i negativeNudge = _mm512_set1_epi64(1 - (int64_t{1} << 30));
  const __m512i truncationBias = _mm512_set1_epi64((int64_t{1} << 31) - 1);
  auto half = [&](__m512i x, __m512i y) {
    const __m512i product = _mm512_mul_epi32(x, y);  // even lanes, sign-extended, 64-bit
    const __mmask8 negative = _mm512_cmplt_epi64_mask(product, zero);
    __m512i s =
        _mm512_add_epi64(product, _mm512_mask_blend_epi64(negative, positiveNudge, negativeNudge));
    // Division by 2^31 truncating towards zero: bias negative values before the shift.
    const __mmask8 sNegative = _mm512_cmplt_epi64_mask(s, zero);
    s = _mm512_mask_add_epi64(s, sNegative, s, truncationBias);
    return _mm512_srai_epi64(s, 31);
  };
  const __m512i even = half(a, b);
  const __m512i odd = half(_mm512_srli_epi64(a, 32), _mm512_srli_epi64(b, 32));
  return _mm512_mask_blend_epi32(0xAAAA, even, _mm512_slli_epi64(odd, 32));
}

// fixed::roundingDivideByPOT with a per-lane exponent in [0, 31].
inline __m512i roundingDivideByPot(__m512i x, __m512i exponent) {
  const __m512i one = _mm512_set1_epi32(1);
  const __m512i mask = _mm512_sub_epi32(_mm512_sllv_epi32(one, exponent), one);
  const __m512i remainder = _mm512_and_si512(x, mask);
  const __mmask16 negative = _mm512_cmplt_epi32_mask(x, _mm512_setzero_si512());
  const __m512i threshold =
      _mm512_mask_add_epi32(_mm512_srli_epi32(mask, 1), negative, _mm512_srli_epi32(mask, 1), one);
  const __mmask16 roundUp = _mm512_cmpgt_epi32_mask(remainder, threshold);
  return _mm512_mask_add_epi32(_mm512_srav_epi32(x, exponent), roundUp,
                               _mm512_srav_epi32(x, exponent), one);
}

// fixed::saturatingLeftShift with a per-lane shift in [0, 30].
inline __m512i saturatingLeftShift(__m512i x, __m512i shift) {
  const __m512i shifted = _mm512_sllv_epi32(x, shift);
  const __mmask16 overflow = _mm512_cmpneq_epi32_mask(_mm512_srav_epi32(shifted, shift), x);
  const __mmask16 negative = _mm512_cmplt_epi32_mask(x, _mm512_setzero_si512());
  const __m512i saturated =
      _mm512_mask_blend_epi32(negative, _mm512_set1_epi32(0x7FFFFFFF),
                              _mm512_set1_epi32(static_cast<int32_t>(0x80000000u)));
  return _mm512_mask_blend_epi32(overflow, shifted, saturated);
}

void requantizeAvx512(const int32_t* acc, size_t count, const RequantTable& t, uint8_t* out) {
  const __m512i zeroPoint = _mm512_set1_epi32(t.zeroPoint);
  const __m512i lo = _mm512_set1_epi32(t.lo), hi = _mm512_set1_epi32(255);
  const __m512i zero = _mm512_setzero_si512();
  size_t c = 0;
  for (size_t i = 0; i < count; i += kLanes) {
    const size_t left = count - i;
    const __mmask16 mask = left >= kLanes ? 0xFFFF : static_cast<__mmask16>((1u << left) - 1);
    __m512i x = _mm512_maskz_loadu_epi32(mask, acc + i);
    x = _mm512_add_epi32(x, _mm512_loadu_si512(t.bias.data() + c));
    const __m512i shift = _mm512_loadu_si512(t.shift.data() + c);
    const __m512i leftShift = _mm512_max_epi32(shift, zero);
    const __m512i rightShift = _mm512_max_epi32(_mm512_sub_epi32(zero, shift), zero);
    x = saturatingLeftShift(x, leftShift);
    x = doublingHighMul(x, _mm512_loadu_si512(t.multiplier.data() + c));
    x = roundingDivideByPot(x, rightShift);
    x = _mm512_min_epi32(_mm512_max_epi32(_mm512_add_epi32(x, zeroPoint), lo), hi);
    _mm_mask_storeu_epi8(out + i, mask, _mm512_cvtepi32_epi8(x));
    c += kLanes;
    if (c == static_cast<size_t>(t.period)) c = 0;
  }
}

// fixed::multiplyByQuantizedMultiplier with one multiplier and shift for all lanes.
inline __m512i multiplyByQuantizedMultiplier(__m512i x, fixed::QuantizedMultiplier m) {
  const int left = m.shift > 0 ? m.shift : 0, right = m.shift > 0 ? 0 : -m.shift;
  x = saturatingLeftShift(x, _mm512_set1_epi32(left));
  x = doublingHighMul(x, _mm512_set1_epi32(m.multiplier));
  return roundingDivideByPot(x, _mm512_set1_epi32(right));
}

// The per-input terms of quantizedAdd depend on one byte each: 256-entry tables, read with
// gathers, leave one vector rescale per 16 elements instead of three.
void addAvx512(const uint8_t* a, const uint8_t* b, size_t count, const fixed::AddParams& p,
               uint8_t* out) {
  alignas(64) int32_t term1[256], term2[256];
  for (int v = 0; v < 256; ++v) {
    term1[v] = fixed::multiplyByQuantizedMultiplier(
        (v - p.zeroPoint1) * (1 << fixed::kAddLeftShift), p.input1.multiplier, p.input1.shift);
    term2[v] = fixed::multiplyByQuantizedMultiplier(
        (v - p.zeroPoint2) * (1 << fixed::kAddLeftShift), p.input2.multiplier, p.input2.shift);
  }
  const __m512i outZp = _mm512_set1_epi32(p.outZeroPoint);
  const __m512i lo = _mm512_set1_epi32(p.lo), hi = _mm512_set1_epi32(255);
  for (size_t i = 0; i < count; i += kLanes) {
    const size_t left = count - i;
    const __mmask16 mask = left >= kLanes ? 0xFFFF : static_cast<__mmask16>((1u << left) - 1);
    const __m512i va = _mm512_cvtepu8_epi32(_mm_maskz_loadu_epi8(mask, a + i));
    const __m512i vb = _mm512_cvtepu8_epi32(_mm_maskz_loadu_epi8(mask, b + i));
    const __m512i s1 = _mm512_i32gather_epi32(va, term1, 4);
    const __m512i s2 = _mm512_i32gather_epi32(vb, term2, 4);
    __m512i sum =
        _mm512_add_epi32(multiplyByQuantizedMultiplier(_mm512_add_epi32(s1, s2), p.output), outZp);
    sum = _mm512_min_epi32(_mm512_max_epi32(sum, lo), hi);
    _mm_mask_storeu_epi8(out + i, mask, _mm512_cvtepi32_epi8(sum));
  }
}

}  // namespace

const Int8Kernel* avx512VnniKernel() {
  static const Int8Kernel kernel = {"avx512vnni",     4,        packVnni, gemmVnni, gemmPatchesVnni,
                                    requantizeAvx512, addAvx512};
  return &kernel;
}

}  // namespace rig::rnnet
