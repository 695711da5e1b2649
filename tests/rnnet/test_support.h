// Shared helpers of the RN-Net tests: the golden input formula and the data paths.
#pragma once

#include <cmath>
#include <string>

#include "pipeline/rnnet/tensor.h"

namespace rig::rnnet::test {

inline std::string dataDir() {
  return std::string(RIG_RNNET_TEST_DATA_DIR);
}

// Same formula as tools/rnnet/make_golden.py golden_input (computed in double, stored float).
inline Tensor goldenInput(int h, int w) {
  Tensor t = Tensor::makeFloat(h, w, 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = t.f.data() + (static_cast<size_t>(y) * w + x) * 4;
      p[0] = static_cast<float>(0.5 + 0.4 * std::sin(0.07 * x + 0.13 * y));
      p[1] = static_cast<float>(0.5 + 0.4 * std::sin(0.05 * x - 0.11 * y + 1.0));
      p[2] = static_cast<float>(0.5 + 0.4 * std::cos(0.03 * x + 0.09 * y + 2.0));
      p[3] = static_cast<float>(2.0 + 1.5 * std::sin(0.021 * x) * std::cos(0.037 * y));
    }
  return t;
}

}  // namespace rig::rnnet::test
