// The portable reference int8 kernel: plain loops, always built, the definition of correct.
#include <cstring>

#include "pipeline/rnnet/int8_kernel.h"

namespace rig::rnnet {

namespace {

void packScalar(const int8_t* w, int cout, int depth, PackedWeights& out) {
  out.cout = cout;
  out.depth = depth;
  out.paddedDepth = depth;
  out.bytes.assign(w, w + static_cast<size_t>(cout) * depth);
  out.rowSum.assign(cout, 0);
  for (int o = 0; o < cout; ++o)
    for (int k = 0; k < depth; ++k) out.rowSum[o] += w[static_cast<size_t>(o) * depth + k];
}

void gemmScalar(const uint8_t* a, int rows, const PackedWeights& w, int32_t* acc) {
  for (int r = 0; r < rows; ++r) {
    const uint8_t* row = a + static_cast<size_t>(r) * w.paddedDepth;
    for (int o = 0; o < w.cout; ++o) {
      const int8_t* wo = w.bytes.data() + static_cast<size_t>(o) * w.depth;
      int32_t sum = 0;
      for (int k = 0; k < w.depth; ++k) sum += static_cast<int32_t>(row[k]) * wo[k];
      acc[static_cast<size_t>(r) * w.cout + o] = sum;
    }
  }
}

}  // namespace

const Int8Kernel& scalarKernel() {
  static const Int8Kernel kernel = {"scalar", 1, packScalar, gemmScalar};
  return kernel;
}

}  // namespace rig::rnnet
