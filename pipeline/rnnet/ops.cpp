// The non-convolution RN-Net operations, float and uint8.
#include "pipeline/rnnet/ops.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pipeline/core/error.h"
#include "pipeline/rnnet/fixed_point.h"

namespace rig::rnnet {

namespace {

// Wrap-around column index (the panorama's +-180 degree seam).
inline int wrapColumn(int x, int width) {
  x %= width;
  return x < 0 ? x + width : x;
}

template <typename T>
void maxPoolRows(const T* in, int h, int w, int c, const Node& n, T* out, int ow, int y0, int y1,
                 T lowest) {
  for (int oy = y0; oy < y1; ++oy)
    for (int ox = 0; ox < ow; ++ox) {
      T* o = out + (static_cast<size_t>(oy) * ow + ox) * c;
      std::fill(o, o + c, lowest);
      for (int ky = 0; ky < n.k; ++ky) {
        const int y = oy * n.stride - n.pad + ky;
        if (y < 0 || y >= h) continue;  // height padding: -inf, never the maximum
        for (int kx = 0; kx < n.k; ++kx) {
          const T* p =
              in + (static_cast<size_t>(y) * w + wrapColumn(ox * n.stride - n.pad + kx, w)) * c;
          for (int ch = 0; ch < c; ++ch) o[ch] = std::max(o[ch], p[ch]);
        }
      }
    }
}

// PyTorch's source index for align_corners=False (area_pixel_compute_source_index, linear).
struct LinearTap {
  int i0, i1;
  float l0, l1;  // float weights
  int w0, w1;    // integer weights in units of 1 / (2 factor)
};

std::vector<LinearTap> linearTaps(int outExtent, int inExtent, int factor) {
  std::vector<LinearTap> taps(outExtent);
  const float scale = 1.0f / static_cast<float>(factor);
  for (int o = 0; o < outExtent; ++o) {
    float src = scale * (static_cast<float>(o) + 0.5f) - 0.5f;
    src = std::max(src, 0.0f);
    const int i0 = std::min(static_cast<int>(src), inExtent - 1);
    const float lambda = std::clamp(src - static_cast<float>(i0), 0.0f, 1.0f);
    const int i1 = i0 + (i0 < inExtent - 1 ? 1 : 0);
    const int twice = std::max(2 * o + 1 - factor, 0);  // 2 factor * src, exact
    const int frac = twice - (twice / (2 * factor)) * (2 * factor);
    taps[o] = {i0, i1, 1.0f - lambda, lambda, 2 * factor - frac, frac};
  }
  return taps;
}

}  // namespace

Tensor inputNorm(const Tensor& in, const Node& n, ThreadPool& pool) {
  Tensor out = Tensor::makeFloat(in.height, in.width, in.channels);
  const size_t rowPixels = in.width;
  pool.parallelFor(
      in.height,
      [&](int y0, int y1) {
        for (size_t p = y0 * rowPixels; p < y1 * rowPixels; ++p)
          for (int c = 0; c < in.channels; ++c)
            out.f[p * in.channels + c] = in.f[p * in.channels + c] * n.scale[c] + n.shift[c];
      },
      static_cast<double>(in.width) * in.channels);
  return out;
}

Tensor maxPool(const Tensor& in, const Node& n, ThreadPool& pool) {
  const int oh = windowOutputExtent(in.height, n.k, n.stride, n.pad);
  const int ow = windowOutputExtent(in.width, n.k, n.stride, n.pad);
  if (in.quantized) {
    Tensor out = Tensor::makeQuantized(oh, ow, in.channels, in.q);
    pool.parallelFor(
        oh,
        [&](int y0, int y1) {
          maxPoolRows<uint8_t>(in.u8.data(), in.height, in.width, in.channels, n, out.u8.data(), ow,
                               y0, y1, 0);
        },
        static_cast<double>(ow) * in.channels * n.k * n.k);
    return out;
  }
  Tensor out = Tensor::makeFloat(oh, ow, in.channels);
  pool.parallelFor(
      oh,
      [&](int y0, int y1) {
        maxPoolRows<float>(in.f.data(), in.height, in.width, in.channels, n, out.f.data(), ow, y0,
                           y1, -std::numeric_limits<float>::infinity());
      },
      static_cast<double>(ow) * in.channels * n.k * n.k);
  return out;
}

Tensor avgPool(const Tensor& in, const Node& n) {
  const int oh = in.height / n.k, ow = in.width / n.k, c = in.channels;
  Tensor out = Tensor::makeFloat(oh, ow, c);
  const float inv = 1.0f / static_cast<float>(n.k * n.k);
  std::vector<float> sum(c);
  for (int oy = 0; oy < oh; ++oy)
    for (int ox = 0; ox < ow; ++ox) {
      std::fill(sum.begin(), sum.end(), 0.0f);
      for (int ky = 0; ky < n.k; ++ky)
        for (int kx = 0; kx < n.k; ++kx) {
          const float* p =
              in.f.data() + (static_cast<size_t>(oy * n.k + ky) * in.width + ox * n.k + kx) * c;
          for (int ch = 0; ch < c; ++ch) sum[ch] += p[ch];
        }
      float* o = out.f.data() + (static_cast<size_t>(oy) * ow + ox) * c;
      for (int ch = 0; ch < c; ++ch) o[ch] = sum[ch] * inv;
    }
  return out;
}

namespace {

// Bilinear x2 of uint8 in units of quarters per axis: output column 2i blends columns
// (i - 1, i) as (1, 3), column 2i + 1 blends (i, i + 1) as (3, 1), clamped at the ends (the
// same taps and weights as linearTaps for factor 2). Rows the same way; the sum of 16ths is
// rounded half up, exactly as the generic path.
void widenRowTimesTwo(const uint8_t* __restrict row, int w, int c, uint16_t* __restrict out) {
  for (int i = 0; i < w; ++i) {
    const uint8_t* left = row + static_cast<size_t>(i > 0 ? i - 1 : 0) * c;
    const uint8_t* mid = row + static_cast<size_t>(i) * c;
    const uint8_t* right = row + static_cast<size_t>(i + 1 < w ? i + 1 : w - 1) * c;
    uint16_t* even = out + static_cast<size_t>(2 * i) * c;
    uint16_t* odd = even + c;
    for (int ch = 0; ch < c; ++ch) {
      even[ch] = static_cast<uint16_t>(left[ch] + 3 * mid[ch]);
      odd[ch] = static_cast<uint16_t>(3 * mid[ch] + right[ch]);
    }
  }
}

Tensor upsampleTimesTwo(const Tensor& in, ThreadPool& pool) {
  const int h = in.height, w = in.width, c = in.channels;
  Tensor out = Tensor::makeQuantized(2 * h, 2 * w, c, in.q);
  const size_t rowOut = static_cast<size_t>(2 * w) * c, rowIn = static_cast<size_t>(w) * c;
  const uint8_t* src = in.u8.data();
  uint8_t* dst = out.u8.data();
  pool.parallelFor(
      2 * h,
      [&](int y0, int y1) {
        // Each input row is widened once: three slots hold rows i - 1, i, i + 1.
        std::vector<uint16_t> slots(3 * rowOut);
        int held[3] = {-1, -1, -1};
        auto widened = [&](int row) {
          uint16_t* slot = slots.data() + static_cast<size_t>(row % 3) * rowOut;
          if (held[row % 3] != row) {
            widenRowTimesTwo(src + row * rowIn, w, c, slot);
            held[row % 3] = row;
          }
          return static_cast<const uint16_t*>(slot);
        };
        for (int oy = y0; oy < y1; ++oy) {
          const int i = oy / 2;
          // Even rows take row i - 1 with weight 1, odd rows row i + 1; row i has weight 3.
          const int other = oy % 2 == 0 ? std::max(i - 1, 0) : std::min(i + 1, h - 1);
          const uint16_t* __restrict near = widened(i);
          const uint16_t* __restrict far = widened(other);
          uint8_t* __restrict o = dst + oy * rowOut;
          for (size_t j = 0; j < rowOut; ++j)
            o[j] = static_cast<uint8_t>((3 * near[j] + far[j] + 8) >> 4);
        }
      },
      static_cast<double>(rowOut) * 4);
  return out;
}

}  // namespace

Tensor upsample(const Tensor& in, const Node& n, ThreadPool& pool) {
  if (in.quantized && n.factor == 2) return upsampleTimesTwo(in, pool);
  return upsampleGeneric(in, n, pool);
}

Tensor upsampleGeneric(const Tensor& in, const Node& n, ThreadPool& pool) {
  const int f = n.factor, oh = in.height * f, ow = in.width * f, c = in.channels;
  const std::vector<LinearTap> rows = linearTaps(oh, in.height, f);
  const std::vector<LinearTap> cols = linearTaps(ow, in.width, f);
  if (in.quantized) {
    Tensor out = Tensor::makeQuantized(oh, ow, c, in.q);
    const int denominator = 4 * f * f, half = denominator / 2;
    int shift = 0;
    while ((1 << shift) < denominator) ++shift;
    const bool powerOfTwo = (1 << shift) == denominator;  // values are non-negative: >> == /
    pool.parallelFor(
        oh,
        [&](int y0, int y1) {
          for (int oy = y0; oy < y1; ++oy) {
            const LinearTap& ty = rows[oy];
            const uint8_t* r0 = in.u8.data() + static_cast<size_t>(ty.i0) * in.width * c;
            const uint8_t* r1 = in.u8.data() + static_cast<size_t>(ty.i1) * in.width * c;
            uint8_t* o = out.u8.data() + static_cast<size_t>(oy) * ow * c;
            for (int ox = 0; ox < ow; ++ox) {
              const LinearTap& tx = cols[ox];
              const size_t a = static_cast<size_t>(tx.i0) * c, b = static_cast<size_t>(tx.i1) * c;
              for (int ch = 0; ch < c; ++ch) {
                const int top = tx.w0 * r0[a + ch] + tx.w1 * r0[b + ch];
                const int bottom = tx.w0 * r1[a + ch] + tx.w1 * r1[b + ch];
                const int sum = ty.w0 * top + ty.w1 * bottom + half;
                o[static_cast<size_t>(ox) * c + ch] =
                    static_cast<uint8_t>(powerOfTwo ? sum >> shift : sum / denominator);
              }
            }
          }
        },
        static_cast<double>(ow) * c * 4);
    return out;
  }
  Tensor out = Tensor::makeFloat(oh, ow, c);
  pool.parallelFor(
      oh,
      [&](int y0, int y1) {
        for (int oy = y0; oy < y1; ++oy) {
          const LinearTap& ty = rows[oy];
          const float* r0 = in.f.data() + static_cast<size_t>(ty.i0) * in.width * c;
          const float* r1 = in.f.data() + static_cast<size_t>(ty.i1) * in.width * c;
          float* o = out.f.data() + static_cast<size_t>(oy) * ow * c;
          for (int ox = 0; ox < ow; ++ox) {
            const LinearTap& tx = cols[ox];
            const size_t a = static_cast<size_t>(tx.i0) * c, b = static_cast<size_t>(tx.i1) * c;
            for (int ch = 0; ch < c; ++ch)
              o[static_cast<size_t>(ox) * c + ch] =
                  ty.l0 * (tx.l0 * r0[a + ch] + tx.l1 * r0[b + ch]) +
                  ty.l1 * (tx.l0 * r1[a + ch] + tx.l1 * r1[b + ch]);
          }
        }
      },
      static_cast<double>(ow) * c * 4);
  return out;
}

Tensor add(const Tensor& a, const Tensor& b, const Node& n, ThreadPool& pool,
           const Int8Kernel* kernel) {
  if (a.height != b.height || a.width != b.width || a.channels != b.channels)
    throw Error("rnnet add: input sizes differ (" + std::to_string(a.height) + "x" +
                std::to_string(a.width) + " vs " + std::to_string(b.height) + "x" +
                std::to_string(b.width) +
                "); the input size must be divisible by the net's strides");
  const int rows = a.height;
  const size_t rowElements = static_cast<size_t>(a.width) * a.channels;
  if (a.quantized) {
    Tensor out = Tensor::makeQuantized(a.height, a.width, a.channels, n.outQ);
    const fixed::AddParams p = fixed::makeAddParams(
        a.q.scale, a.q.zeroPoint, b.q.scale, b.q.zeroPoint, n.outQ.scale, n.outQ.zeroPoint, n.relu);
    if (kernel && kernel->add != addReference) {  // a vector version of quantizedAdd
      pool.parallelFor(
          rows,
          [&](int y0, int y1) {
            kernel->add(a.u8.data() + y0 * rowElements, b.u8.data() + y0 * rowElements,
                        (y1 - y0) * rowElements, p, out.u8.data() + y0 * rowElements);
          },
          static_cast<double>(rowElements));
      return out;
    }
    // quantizedAdd splits into per-input terms (functions of one byte each) and one final
    // rescale of their sum, so two 256-entry tables of the terms give the same result; for big
    // tensors a 256 x 256 table of the whole function is faster still. All three are exact.
    int32_t scaled1[256], scaled2[256];
    for (int v = 0; v < 256; ++v) {
      scaled1[v] = fixed::multiplyByQuantizedMultiplier(
          (v - p.zeroPoint1) * (1 << fixed::kAddLeftShift), p.input1.multiplier, p.input1.shift);
      scaled2[v] = fixed::multiplyByQuantizedMultiplier(
          (v - p.zeroPoint2) * (1 << fixed::kAddLeftShift), p.input2.multiplier, p.input2.shift);
    }
    auto finish = [&p](int32_t sum) {
      const int32_t v =
          fixed::multiplyByQuantizedMultiplier(sum, p.output.multiplier, p.output.shift) +
          p.outZeroPoint;
      return static_cast<uint8_t>(std::clamp(v, p.lo, int32_t{255}));
    };
    const size_t elements = a.elements();
    std::vector<uint8_t> table;
    if (elements >= 2 * 65536) {
      table.resize(65536);
      pool.parallelFor(
          256,
          [&](int a0, int a1) {
            for (int x = a0; x < a1; ++x)
              for (int y = 0; y < 256; ++y) table[x * 256 + y] = finish(scaled1[x] + scaled2[y]);
          },
          256.0 * 8);
    }
    const uint8_t* __restrict pa = a.u8.data();
    const uint8_t* __restrict pb = b.u8.data();
    const uint8_t* __restrict lookup = table.data();
    uint8_t* __restrict po = out.u8.data();
    pool.parallelFor(
        rows,
        [&](int y0, int y1) {
          const size_t begin = y0 * rowElements, end = y1 * rowElements;
          if (lookup) {
            for (size_t i = begin; i < end; ++i) po[i] = lookup[pa[i] * 256 + pb[i]];
          } else {
            for (size_t i = begin; i < end; ++i) po[i] = finish(scaled1[pa[i]] + scaled2[pb[i]]);
          }
        },
        static_cast<double>(rowElements));
    return out;
  }
  Tensor out = Tensor::makeFloat(a.height, a.width, a.channels);
  pool.parallelFor(
      rows,
      [&](int y0, int y1) {
        for (size_t i = y0 * rowElements; i < y1 * rowElements; ++i) {
          const float s = a.f[i] + b.f[i];
          out.f[i] = n.relu ? std::max(s, 0.0f) : s;
        }
      },
      static_cast<double>(rowElements));
  return out;
}

Tensor sigmoid(const Tensor& in, ThreadPool& pool) {
  Tensor out = Tensor::makeFloat(in.height, in.width, in.channels);
  const size_t row = static_cast<size_t>(in.width) * in.channels;
  pool.parallelFor(
      in.height,
      [&](int y0, int y1) {
        for (size_t i = y0 * row; i < y1 * row; ++i) out.f[i] = 1.0f / (1.0f + std::exp(-in.f[i]));
      },
      static_cast<double>(row) * 10);
  return out;
}

Tensor normalizeFacing(const Tensor& in, const Node& n, ThreadPool& pool) {
  Tensor out = Tensor::makeFloat(in.height, in.width, 3);
  const double pi = 3.14159265358979323846;
  std::vector<double> sinLambda(in.width), cosLambda(in.width);
  for (int x = 0; x < in.width; ++x) {
    const double lambda = 2 * pi * (x + 0.5) / in.width - pi;
    sinLambda[x] = std::sin(lambda);
    cosLambda[x] = std::cos(lambda);
  }
  pool.parallelFor(
      in.height,
      [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
          const double phi = pi * (y + 0.5) / in.height - pi / 2;
          const double cosPhi = std::cos(phi), sinPhi = std::sin(phi);
          for (int x = 0; x < in.width; ++x) {
            // Directions rounded to float from double, as the PyTorch model does.
            const float d[3] = {static_cast<float>(cosPhi * sinLambda[x]),
                                static_cast<float>(sinPhi),
                                static_cast<float>(cosPhi * cosLambda[x])};
            const float* v = in.f.data() + (static_cast<size_t>(y) * in.width + x) * 3;
            const float norm = std::max(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), n.eps);
            float u[3] = {v[0] / norm, v[1] / norm, v[2] / norm};
            const float facing = u[0] * d[0] + u[1] * d[1] + u[2] * d[2] > 0 ? -1.0f : 1.0f;
            float* o = out.f.data() + (static_cast<size_t>(y) * in.width + x) * 3;
            for (int c = 0; c < 3; ++c) o[c] = u[c] * facing;
          }
        }
      },
      static_cast<double>(in.width) * 20);
  return out;
}

Tensor quantize(const Tensor& in, const Node& n, ThreadPool& pool) {
  Tensor out = Tensor::makeQuantized(in.height, in.width, in.channels, n.outQ);
  const size_t row = static_cast<size_t>(in.width) * in.channels;
  pool.parallelFor(
      in.height,
      [&](int y0, int y1) {
        const float* __restrict src = in.f.data();
        uint8_t* __restrict dst = out.u8.data();
        for (size_t i = y0 * row; i < y1 * row; ++i)
          dst[i] = fixed::quantizeValue(src[i], n.outQ.scale, n.outQ.zeroPoint);
      },
      static_cast<double>(row) * 4);
  return out;
}

Tensor dequantize(const Tensor& in) {
  if (!in.quantized) return in;
  Tensor out = Tensor::makeFloat(in.height, in.width, in.channels);
  for (size_t i = 0; i < in.u8.size(); ++i)
    out.f[i] = in.q.scale * static_cast<float>(static_cast<int32_t>(in.u8[i]) - in.q.zeroPoint);
  return out;
}

}  // namespace rig::rnnet
