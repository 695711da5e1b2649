// The portable reference int8 kernel: plain loops, always built, the definition of correct.
#include <cstring>
#include <numeric>

#include "pipeline/rnnet/fixed_point.h"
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

RequantTable makeRequantTable(const std::vector<int32_t>& bias,
                              const std::vector<int32_t>& multiplier,
                              const std::vector<int32_t>& shift, int32_t zeroPoint, int32_t lo) {
  RequantTable t;
  t.cout = static_cast<int>(bias.size());
  t.period = std::lcm(t.cout, 16);
  for (int i = 0; i < t.period; ++i) {
    t.bias.push_back(bias[i % t.cout]);
    t.multiplier.push_back(multiplier[i % t.cout]);
    t.shift.push_back(shift[i % t.cout]);
  }
  t.zeroPoint = zeroPoint;
  t.lo = lo;
  return t;
}

void requantizeReference(const int32_t* acc, size_t count, const RequantTable& t, uint8_t* out) {
  size_t c = 0;
  for (size_t i = 0; i < count; ++i) {
    out[i] =
        fixed::requantize(acc[i] + t.bias[c], {t.multiplier[c], t.shift[c]}, t.zeroPoint, t.lo);
    if (++c == static_cast<size_t>(t.period)) c = 0;
  }
}

void addReference(const uint8_t* a, const uint8_t* b, size_t count, const fixed::AddParams& p,
                  uint8_t* out) {
  for (size_t i = 0; i < count; ++i) out[i] = fixed::quantizedAdd(a[i], b[i], p);
}

const Int8Kernel& scalarKernel() {
  static const Int8Kernel kernel = {
      "scalar", 1, packScalar, gemmScalar, nullptr, requantizeReference, addReference};
  return kernel;
}

}  // namespace rig::rnnet
