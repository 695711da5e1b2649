// Consistency checks of an RN-Net graph, so a bad model file fails at load with a clear message.
#include "pipeline/rnnet/graph.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pipeline/core/error.h"

namespace rig::rnnet {

const char* opName(OpType op) {
  switch (op) {
    case OpType::InputNorm:
      return "input_norm";
    case OpType::Conv:
      return "conv";
    case OpType::MaxPool:
      return "maxpool";
    case OpType::AvgPool:
      return "avgpool";
    case OpType::Upsample:
      return "upsample";
    case OpType::Add:
      return "add";
    case OpType::Sigmoid:
      return "sigmoid";
    case OpType::NormalizeFacing:
      return "normalize_facing";
    case OpType::Quantize:
      return "quantize";
  }
  return "?";
}

bool Graph::isInt8() const {
  return std::any_of(nodes.begin(), nodes.end(),
                     [](const Node& n) { return n.op == OpType::Quantize || n.quantized; });
}

namespace {

void reduce(ValueInfo& v) {
  const int g = std::gcd(v.num, v.den);
  v.num /= g;
  v.den /= g;
}

}  // namespace

std::vector<ValueInfo> validateGraph(const Graph& graph, const std::string& what) {
  auto fail = [&](size_t index, const std::string& message) {
    throw Error(what + ": node " + std::to_string(index) + " (" + opName(graph.nodes[index].op) +
                "): " + message);
  };
  if (graph.numValues <= 0 || graph.numValues > 1000000)
    throw Error(what + ": bad value count " + std::to_string(graph.numValues));
  if (graph.input < 0 || graph.input >= graph.numValues || graph.inputChannels <= 0 ||
      graph.inputChannels > 64)
    throw Error(what + ": bad input value or channel count");
  std::vector<ValueInfo> info(graph.numValues);
  info[graph.input] = {graph.inputChannels, false, {}, 1, 1, true};

  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const Node& n = graph.nodes[i];
    const size_t arity = n.op == OpType::Add ? 2 : 1;
    if (n.inputs.size() != arity) fail(i, "expects " + std::to_string(arity) + " input(s)");
    for (int in : n.inputs)
      if (in < 0 || in >= graph.numValues || !info[in].defined)
        fail(i, "input value " + std::to_string(in) + " is not defined before use");
    if (n.output < 0 || n.output >= graph.numValues || info[n.output].defined)
      fail(i, "output value " + std::to_string(n.output) + " is out of range or defined twice");
    ValueInfo in = info[n.inputs[0]];
    ValueInfo out = in;
    switch (n.op) {
      case OpType::InputNorm:
        if (in.quantized) fail(i, "needs a float input");
        if (n.scale.size() != static_cast<size_t>(in.channels) || n.shift.size() != n.scale.size())
          fail(i, "scale/shift must have one value per channel");
        break;
      case OpType::Conv: {
        if (n.k < 1 || n.k > 15 || n.k % 2 == 0 || n.pad != n.k / 2 || n.stride < 1 || n.stride > 4)
          fail(i, "unsupported kernel/stride/padding");
        if (n.cin != in.channels)
          fail(i, "cin " + std::to_string(n.cin) + " but the input has " +
                      std::to_string(in.channels) + " channels");
        if (n.cout < 1 || n.cout > 4096) fail(i, "bad cout");
        const size_t weights = static_cast<size_t>(n.cout) * n.k * n.k * n.cin;
        if (n.quantized != in.quantized) fail(i, "input type does not match the convolution");
        if (n.quantized) {
          if (n.qweight.size() != weights || n.qbias.size() != static_cast<size_t>(n.cout) ||
              n.weightScale.size() != static_cast<size_t>(n.cout))
            fail(i, "int8 weight, bias or scale size mismatch");
          for (float s : n.weightScale)
            if (!(s > 0) || !std::isfinite(s)) fail(i, "weight scales must be positive");
          if (!n.floatOutput &&
              (!(n.outQ.scale > 0) || n.outQ.zeroPoint < 0 || n.outQ.zeroPoint > 255))
            fail(i, "bad output quantization");
        } else if (n.weight.size() != weights || n.bias.size() != static_cast<size_t>(n.cout)) {
          fail(i, "weight or bias size mismatch");
        }
        out.channels = n.cout;
        out.quantized = n.quantized && !n.floatOutput;
        out.q = n.outQ;
        out.den *= n.stride;
        break;
      }
      case OpType::MaxPool:
        if (n.k < 1 || n.k > 15 || n.k % 2 == 0 || n.pad != n.k / 2 || n.stride < 1 || n.stride > 4)
          fail(i, "unsupported kernel/stride/padding");
        out.den *= n.stride;
        break;
      case OpType::AvgPool:
        if (in.quantized) fail(i, "needs a float input");
        if (n.k < 1 || n.k > 16) fail(i, "bad kernel size");
        out.den *= n.k;
        break;
      case OpType::Upsample:
        if (n.factor < 1 || n.factor > 16) fail(i, "bad factor");
        out.num *= n.factor;
        break;
      case OpType::Add: {
        const ValueInfo& b = info[n.inputs[1]];
        if (b.channels != in.channels || b.quantized != in.quantized ||
            static_cast<long>(b.num) * in.den != static_cast<long>(in.num) * b.den)
          fail(i, "inputs differ in channels, type or size");
        if (in.quantized) {
          if (!(n.outQ.scale > 0) || n.outQ.zeroPoint < 0 || n.outQ.zeroPoint > 255)
            fail(i, "bad output quantization");
          out.q = n.outQ;
        }
        break;
      }
      case OpType::Sigmoid:
      case OpType::NormalizeFacing:
        if (in.quantized) fail(i, "needs a float input");
        if (n.op == OpType::NormalizeFacing && in.channels != 3) fail(i, "needs 3 channels");
        break;
      case OpType::Quantize:
        if (in.quantized) fail(i, "needs a float input");
        if (!(n.outQ.scale > 0) || n.outQ.zeroPoint < 0 || n.outQ.zeroPoint > 255)
          fail(i, "bad quantization");
        out.quantized = true;
        out.q = n.outQ;
        break;
    }
    reduce(out);
    out.defined = true;
    info[n.output] = out;
  }
  for (int o : {graph.reflectance, graph.normal}) {
    if (o < 0 || o >= graph.numValues || !info[o].defined || info[o].quantized ||
        info[o].channels != 3 || info[o].num != info[o].den)
      throw Error(what + ": outputs must be defined 3-channel float values at the input size");
  }
  return info;
}

int requiredInputDivisor(const Graph& graph) {
  const auto info = validateGraph(graph, "graph");
  int divisor = 1;
  for (const ValueInfo& v : info)
    if (v.defined) divisor = std::max(divisor, v.den);
  return divisor;
}

int64_t multiplyAccumulates(const Graph& graph, int height, int width) {
  const auto info = validateGraph(graph, "graph");
  int64_t total = 0;
  for (const Node& n : graph.nodes) {
    if (n.op != OpType::Conv) continue;
    const ValueInfo& out = info[n.output];
    const int64_t pixels = (static_cast<int64_t>(height) * out.num / out.den) *
                           (static_cast<int64_t>(width) * out.num / out.den);
    total += pixels * n.cout * n.k * n.k * n.cin;
  }
  return total;
}

int64_t parameterCount(const Graph& graph) {
  int64_t total = 0;
  for (const Node& n : graph.nodes)
    if (n.op == OpType::Conv) total += static_cast<int64_t>(n.cout) * (n.k * n.k * n.cin + 1);
  return total;
}

}  // namespace rig::rnnet
