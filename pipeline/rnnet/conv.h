// k x k convolutions over NHWC tensors: the float reference and the int8 path (im2col rows
// fed to an Int8Kernel, then fixed-point requantization), both split over output rows.
#pragma once

#include <vector>

#include "pipeline/rnnet/fixed_point.h"
#include "pipeline/rnnet/graph.h"
#include "pipeline/rnnet/int8_kernel.h"
#include "pipeline/rnnet/tensor.h"
#include "pipeline/rnnet/thread_pool.h"

namespace rig::rnnet {

// Float weights transposed to [k][cout] (depth-major) so the inner loop runs over channels.
struct FloatConvPlan {
  std::vector<float> weightByDepth;
};
FloatConvPlan planFloatConv(const Node& n);
Tensor convFloat(const Tensor& in, const Node& n, const FloatConvPlan& plan, ThreadPool& pool);

// Everything an int8 convolution needs besides the input, prepared once per kernel.
struct Int8ConvPlan {
  const Int8Kernel* kernel = nullptr;
  PackedWeights packed;
  std::vector<int32_t> bias;  // qbias[o] - inZeroPoint * sum_k w[o][k]: the zero-point correction
  std::vector<fixed::QuantizedMultiplier> multiplier;  // inScale * weightScale[o] / outScale
  std::vector<float> dequantScale;                     // inScale * weightScale[o] (float output)
  int32_t inZeroPoint = 0;
  RequantTable requant;  // bias + multiplier per channel, tiled for the kernels
};
Int8ConvPlan planInt8Conv(const Node& n, QuantParams inQ, const Int8Kernel& kernel);
Tensor convInt8(const Tensor& in, const Node& n, const Int8ConvPlan& plan, ThreadPool& pool);

}  // namespace rig::rnnet
