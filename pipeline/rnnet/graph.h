// The RN-Net graph as plain data: nodes in execution order over numbered values (tensors).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rig::rnnet {

enum class OpType {
  InputNorm,        // float: x * scale[c] + shift[c]
  Conv,             // k x k, stride, pad (zeros in height, wrap-around in width), bias, ReLU
  MaxPool,          // k x k, stride, pad (-inf in height, wrap-around in width)
  AvgPool,          // k x k, stride k, no padding (float only)
  Upsample,         // bilinear x factor, PyTorch's align_corners=False rule
  Add,              // a + b, optional ReLU
  Sigmoid,          // float only
  NormalizeFacing,  // float only: unit length, flipped to face the camera (n . d <= 0)
  Quantize,         // float -> uint8 with (scale, zeroPoint)
};

const char* opName(OpType op);

// real = scale * (q - zeroPoint), q in [0, 255].
struct QuantParams {
  float scale = 0;
  int32_t zeroPoint = 0;
};

struct Node {
  OpType op = OpType::Conv;
  std::vector<int> inputs;
  int output = -1;
  std::string net;  // "full" / "quarter" (informational; used by tools)

  int k = 0, stride = 1, pad = 0, cin = 0, cout = 0, factor = 0;
  bool relu = false;
  float eps = 0;

  std::vector<float> scale, shift;  // InputNorm
  std::vector<float> weight;        // float Conv, [cout][k][k][cin] (OHWI), BN folded in
  std::vector<float> bias;          // float Conv, [cout]

  // Int8 Conv: symmetric per-output-channel weights w = weightScale[o] * qweight, int32 bias
  // in units of inputScale * weightScale[o]. The output is uint8 with outQ, or float (the
  // heads, whose 3 channels are summed and activated in float) when floatOutput is set.
  bool quantized = false;
  std::vector<int8_t> qweight;
  std::vector<int32_t> qbias;
  std::vector<float> weightScale;
  bool floatOutput = false;
  QuantParams outQ;  // Quantize, int8 Conv, int8 Add
};

struct Graph {
  int numValues = 0;
  int input = 0;  // float NHWC, inputChannels channels
  int inputChannels = 4;
  int reflectance = -1, normal = -1;
  std::vector<Node> nodes;
  std::string configJson = "{}";  // the architecture config the exporter recorded (opaque here)

  bool isInt8() const;
};

// What the graph implies about one value: channel count, type and (for uint8) quantization,
// and its size relative to the input (height = inputHeight * num / den).
struct ValueInfo {
  int channels = 0;
  bool quantized = false;
  QuantParams q;
  int num = 1, den = 1;
  bool defined = false;
};

// Checks the graph for consistency (every value defined once before use, channel counts and
// types match each op, weight sizes, parameters in range) and returns per-value info. Throws
// rig::Error naming `what` (the file) and the node at fault.
std::vector<ValueInfo> validateGraph(const Graph& graph, const std::string& what);

// The input sizes must be divisible by this (stride products of the pyramid).
int requiredInputDivisor(const Graph& graph);

// Multiply-accumulates of all convolutions for one height x width input, and the number of
// convolution weights and biases (BN folded, so a little below the PyTorch parameter count).
int64_t multiplyAccumulates(const Graph& graph, int height, int width);
int64_t parameterCount(const Graph& graph);

}  // namespace rig::rnnet
