// Convolutions: pad (zero/zero-point rows, wrapped columns), then per output row gather
// the k x k x cin patches (im2col: k contiguous runs of k * cin values per patch in NHWC) and
// multiply by the weights.
#include "pipeline/rnnet/conv.h"

#include <algorithm>
#include <cstring>

#include "pipeline/rnnet/ops.h"

namespace rig::rnnet {

namespace {

// Rows [rowBegin, rowEnd) of the input padded with `pad` rows of `fill` above and below and
// `pad` columns wrapped around from the other side of the panorama on the left and right.
// Each worker pads just the rows its output rows read (a few rows of halo are done twice),
// which saves a pass over the tensor and a synchronisation per convolution.
template <typename T>
void padRows(const T* in, int h, int w, int c, int pad, T fill, int rowBegin, int rowEnd, T* out) {
  const size_t rowElements = static_cast<size_t>(w + 2 * pad) * c;
  for (int py = rowBegin; py < rowEnd; ++py) {
    T* row = out + (py - rowBegin) * rowElements;
    const int y = py - pad;
    if (y < 0 || y >= h) {
      std::fill(row, row + rowElements, fill);
      continue;
    }
    const T* src = in + static_cast<size_t>(y) * w * c;
    if (pad <= w) {  // left wrap, the row itself, right wrap
      const size_t padElements = static_cast<size_t>(pad) * c, rowIn = static_cast<size_t>(w) * c;
      std::memcpy(row, src + rowIn - padElements, sizeof(T) * padElements);
      std::memcpy(row + padElements, src, sizeof(T) * rowIn);
      std::memcpy(row + padElements + rowIn, src, sizeof(T) * padElements);
      continue;
    }
    for (int px = 0; px < w + 2 * pad; ++px) {
      int x = (px - pad) % w;
      if (x < 0) x += w;
      std::memcpy(row + static_cast<size_t>(px) * c, src + static_cast<size_t>(x) * c,
                  sizeof(T) * c);
    }
  }
}

// The padded input rows read by output rows [y0, y1): a view of the input itself when there
// is no padding, else a worker-local padded copy. row(py) points at padded row py.
template <typename T>
class PaddedWindow {
 public:
  PaddedWindow(const std::vector<T>& in, int h, int w, int c, const Node& n, T fill, int y0, int y1)
      : rowElements_(static_cast<size_t>(w + 2 * n.pad) * c), begin_(y0 * n.stride) {
    if (n.pad == 0) {
      base_ = in.data();
      begin_ = 0;
      return;
    }
    const int end = std::min((y1 - 1) * n.stride + n.k, h + 2 * n.pad);
    // Worker-local scratch that keeps its pages between calls (every row is overwritten).
    thread_local std::vector<T> scratch;
    const size_t size = static_cast<size_t>(end - begin_) * rowElements_;
    if (scratch.size() < size) scratch.resize(size);
    padRows(in.data(), h, w, c, n.pad, fill, begin_, end, scratch.data());
    base_ = scratch.data();
  }
  const T* row(int py) const { return base_ + static_cast<size_t>(py - begin_) * rowElements_; }
  size_t rowElements() const { return rowElements_; }

 private:
  const T* base_ = nullptr;
  size_t rowElements_;
  int begin_;
};

// Gathers the patches of output row oy into rows of `stride` elements (tail left untouched).
template <typename T>
void gatherPatches(const PaddedWindow<T>& padded, int c, const Node& n, int oy, int ow,
                   size_t stride, T* patches) {
  const size_t run = static_cast<size_t>(n.k) * c;
  for (int ox = 0; ox < ow; ++ox) {
    T* dst = patches + ox * stride;
    for (int ky = 0; ky < n.k; ++ky) {
      const T* src = padded.row(oy * n.stride + ky) + static_cast<size_t>(ox) * n.stride * c;
      std::memcpy(dst + ky * run, src, sizeof(T) * run);
    }
  }
}

}  // namespace

FloatConvPlan planFloatConv(const Node& n) {
  const int depth = n.k * n.k * n.cin;
  FloatConvPlan plan;
  plan.weightByDepth.resize(static_cast<size_t>(depth) * n.cout);
  for (int o = 0; o < n.cout; ++o)
    for (int d = 0; d < depth; ++d)
      plan.weightByDepth[static_cast<size_t>(d) * n.cout + o] =
          n.weight[static_cast<size_t>(o) * depth + d];
  return plan;
}

Tensor convFloat(const Tensor& in, const Node& n, const FloatConvPlan& plan, ThreadPool& pool) {
  const int oh = windowOutputExtent(in.height, n.k, n.stride, n.pad);
  const int ow = windowOutputExtent(in.width, n.k, n.stride, n.pad);
  const int depth = n.k * n.k * n.cin, cout = n.cout;
  Tensor out = Tensor::makeFloat(oh, ow, cout);
  pool.parallelFor(
      oh,
      [&](int y0, int y1) {
        const PaddedWindow<float> padded(in.f, in.height, in.width, in.channels, n, 0.0f, y0, y1);
        std::vector<float> patches(static_cast<size_t>(ow) * depth);
        for (int oy = y0; oy < y1; ++oy) {
          gatherPatches(padded, in.channels, n, oy, ow, depth, patches.data());
          for (int ox = 0; ox < ow; ++ox) {
            float* o = out.f.data() + (static_cast<size_t>(oy) * ow + ox) * cout;
            std::copy(n.bias.begin(), n.bias.end(), o);
            const float* a = patches.data() + static_cast<size_t>(ox) * depth;
            for (int d = 0; d < depth; ++d) {
              const float v = a[d];
              const float* w = plan.weightByDepth.data() + static_cast<size_t>(d) * cout;
              for (int c = 0; c < cout; ++c) o[c] += v * w[c];
            }
            if (n.relu)
              for (int c = 0; c < cout; ++c) o[c] = std::max(o[c], 0.0f);
          }
        }
      },
      static_cast<double>(ow) * cout * depth);
  return out;
}

Int8ConvPlan planInt8Conv(const Node& n, QuantParams inQ, const Int8Kernel& kernel) {
  Int8ConvPlan plan;
  plan.kernel = &kernel;
  const int depth = n.k * n.k * n.cin;
  kernel.pack(n.qweight.data(), n.cout, depth, plan.packed);
  plan.inZeroPoint = inQ.zeroPoint;
  plan.bias.resize(n.cout);
  plan.multiplier.resize(n.cout);
  plan.dequantScale.resize(n.cout);
  for (int o = 0; o < n.cout; ++o) {
    plan.bias[o] = n.qbias[o] - inQ.zeroPoint * plan.packed.rowSum[o];
    const double realScale = static_cast<double>(inQ.scale) * n.weightScale[o];
    plan.dequantScale[o] = static_cast<float>(realScale);
    if (!n.floatOutput) plan.multiplier[o] = fixed::quantizeMultiplier(realScale / n.outQ.scale);
  }
  std::vector<int32_t> multipliers, shifts;
  for (const fixed::QuantizedMultiplier& m : plan.multiplier) {
    multipliers.push_back(m.multiplier);
    shifts.push_back(m.shift);
  }
  plan.requant = makeRequantTable(plan.bias, multipliers, shifts, n.outQ.zeroPoint,
                                  n.relu ? n.outQ.zeroPoint : 0);
  return plan;
}

Tensor convInt8(const Tensor& in, const Node& n, const Int8ConvPlan& plan, ThreadPool& pool) {
  const int oh = windowOutputExtent(in.height, n.k, n.stride, n.pad);
  const int ow = windowOutputExtent(in.width, n.k, n.stride, n.pad);
  const int cout = n.cout;
  const size_t stride = plan.packed.paddedDepth;
  Tensor out =
      n.floatOutput ? Tensor::makeFloat(oh, ow, cout) : Tensor::makeQuantized(oh, ow, cout, n.outQ);
  const Int8Kernel& kernel = *plan.kernel;
  const int run = n.k * in.channels;  // bytes of one patch row, contiguous in NHWC
  const bool inPlace = kernel.gemmPatches && run % kernel.depthAlign == 0;
  pool.parallelFor(
      oh,
      [&](int y0, int y1) {
        // Padding with the zero point: real zero, so the correction folded into plan.bias holds.
        const PaddedWindow<uint8_t> padded(in.u8, in.height, in.width, in.channels, n,
                                           static_cast<uint8_t>(plan.inZeroPoint), y0, y1);
        std::vector<uint8_t> patches(inPlace ? 0 : static_cast<size_t>(ow) * stride, 0);
        std::vector<int32_t> acc(static_cast<size_t>(ow) * cout);
        for (int oy = y0; oy < y1; ++oy) {
          if (inPlace) {
            kernel.gemmPatches(padded.row(oy * n.stride), ow,
                               static_cast<size_t>(n.stride) * in.channels, padded.rowElements(),
                               n.k, run, plan.packed, acc.data());
          } else {
            gatherPatches(padded, in.channels, n, oy, ow, stride, patches.data());
            kernel.gemm(patches.data(), ow, plan.packed, acc.data());
          }
          const size_t base = static_cast<size_t>(oy) * ow * cout;
          if (n.floatOutput) {
            for (int ox = 0; ox < ow; ++ox)
              for (int c = 0; c < cout; ++c) {
                float v =
                    plan.dequantScale[c] *
                    static_cast<float>(acc[static_cast<size_t>(ox) * cout + c] + plan.bias[c]);
                out.f[base + static_cast<size_t>(ox) * cout + c] = n.relu ? std::max(v, 0.0f) : v;
              }
          } else {
            kernel.requantize(acc.data(), acc.size(), plan.requant, out.u8.data() + base);
          }
        }
      },
      static_cast<double>(ow) * cout * n.k * n.k * n.cin / 16);
  return out;
}

}  // namespace rig::rnnet
