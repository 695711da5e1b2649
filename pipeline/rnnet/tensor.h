// An activation tensor of the RN-Net runtime: NHWC (channels innermost), float or uint8.
#pragma once

#include <cstdint>
#include <vector>

#include "pipeline/rnnet/graph.h"

namespace rig::rnnet {

struct Tensor {
  int height = 0, width = 0, channels = 0;
  bool quantized = false;
  QuantParams q;            // when quantized: real = q.scale * (u8 - q.zeroPoint)
  std::vector<float> f;     // float data, [y][x][c]
  std::vector<uint8_t> u8;  // quantized data, [y][x][c]

  size_t elements() const { return static_cast<size_t>(height) * width * channels; }
  static Tensor makeFloat(int h, int w, int c) {
    Tensor t{h, w, c, false, {}, std::vector<float>(static_cast<size_t>(h) * w * c), {}};
    return t;
  }
  static Tensor makeQuantized(int h, int w, int c, QuantParams q) {
    Tensor t{h, w, c, true, q, {}, std::vector<uint8_t>(static_cast<size_t>(h) * w * c)};
    return t;
  }
};

}  // namespace rig::rnnet
