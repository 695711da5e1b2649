// The RN-Net graph operations on NHWC tensors, float and uint8 (convolutions: conv.h).
#pragma once

#include "pipeline/rnnet/graph.h"
#include "pipeline/rnnet/int8_kernel.h"
#include "pipeline/rnnet/tensor.h"
#include "pipeline/rnnet/thread_pool.h"

namespace rig::rnnet {

// Output extent of a k x k window with stride and padding over `extent` input pixels.
inline int windowOutputExtent(int extent, int k, int stride, int pad) {
  return (extent + 2 * pad - k) / stride + 1;
}

Tensor inputNorm(const Tensor& in, const Node& n, ThreadPool& pool);
Tensor maxPool(const Tensor& in, const Node& n, ThreadPool& pool);  // float or uint8
Tensor avgPool(const Tensor& in, const Node& n);                    // float
// Float: PyTorch's bilinear rule in float arithmetic. uint8: the same interpolation with
// integer weights in units of 1/(2 factor) per axis (exact), rounded half up, same q.
Tensor upsample(const Tensor& in, const Node& n, ThreadPool& pool);
// The generic uint8 upsampling (any factor), the reference of the specialised x2 path.
Tensor upsampleGeneric(const Tensor& in, const Node& n, ThreadPool& pool);
// Float or uint8; uint8 uses kernel->add when given (bit-exact with the table/scalar paths).
Tensor add(const Tensor& a, const Tensor& b, const Node& n, ThreadPool& pool,
           const Int8Kernel* kernel = nullptr);
Tensor sigmoid(const Tensor& in, ThreadPool& pool);
Tensor normalizeFacing(const Tensor& in, const Node& n, ThreadPool& pool);
Tensor quantize(const Tensor& in, const Node& n, ThreadPool& pool);
Tensor dequantize(const Tensor& in);

}  // namespace rig::rnnet
