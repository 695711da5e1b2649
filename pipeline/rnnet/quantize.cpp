// Post-training quantization of an RN-Net float graph (min/max calibration).
#include "pipeline/rnnet/quantize.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pipeline/core/error.h"

namespace rig::rnnet {

QuantParams chooseQuantParams(float minValue, float maxValue) {
  const double lo = std::min(0.0, static_cast<double>(minValue));
  const double hi = std::max(0.0, static_cast<double>(maxValue));
  const double scale = std::max((hi - lo) / 255.0, 1e-8);
  const auto zeroPoint = static_cast<int32_t>(std::clamp<long>(std::lround(-lo / scale), 0, 255));
  return {static_cast<float>(scale), zeroPoint};
}

namespace {

struct Range {
  float lo = std::numeric_limits<float>::infinity();
  float hi = -std::numeric_limits<float>::infinity();
};

void quantizeWeights(Node& n, QuantParams inQ) {
  const size_t perChannel = static_cast<size_t>(n.k) * n.k * n.cin;
  n.qweight.resize(n.weight.size());
  n.qbias.resize(n.cout);
  n.weightScale.resize(n.cout);
  for (int o = 0; o < n.cout; ++o) {
    const float* w = n.weight.data() + o * perChannel;
    float maxAbs = 0;
    for (size_t k = 0; k < perChannel; ++k) maxAbs = std::max(maxAbs, std::fabs(w[k]));
    const float scale = maxAbs > 0 ? maxAbs / 127.0f : 1.0f;
    n.weightScale[o] = scale;
    for (size_t k = 0; k < perChannel; ++k)
      n.qweight[o * perChannel + k] =
          static_cast<int8_t>(std::clamp<long>(std::lround(w[k] / scale), -127, 127));
    const double biasUnits =
        static_cast<double>(n.bias[o]) / (static_cast<double>(inQ.scale) * scale);
    n.qbias[o] = static_cast<int32_t>(
        std::clamp<double>(std::round(biasUnits), -2147483647.0, 2147483647.0));
  }
  n.weight.clear();
  n.bias.clear();
  n.quantized = true;
}

}  // namespace

Graph quantizeGraph(const Model& floatModel, const std::vector<Tensor>& calibrationInputs,
                    int threads) {
  const Graph& g = floatModel.graph();
  if (g.isInt8()) throw Error("rnnet quantizer: the model is already int8");
  if (calibrationInputs.empty()) throw Error("rnnet quantizer: no calibration inputs");

  std::vector<Range> ranges(g.numValues);
  RunOptions options;
  options.threads = threads;
  options.observer = [&](int value, const Tensor& t) {
    auto [lo, hi] = std::minmax_element(t.f.begin(), t.f.end());
    if (lo == t.f.end()) return;
    ranges[value].lo = std::min(ranges[value].lo, *lo);
    ranges[value].hi = std::max(ranges[value].hi, *hi);
  };
  for (const Tensor& input : calibrationInputs) floatModel.runTensor(input, options);

  std::vector<int> producer(g.numValues, -1);
  std::vector<std::vector<int>> consumers(g.numValues);
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    producer[g.nodes[i].output] = static_cast<int>(i);
    for (int in : g.nodes[i].inputs) consumers[in].push_back(static_cast<int>(i));
  }
  auto inNet = [&](int node) { return node >= 0 && !g.nodes[node].net.empty(); };

  Graph q = g;
  q.nodes.clear();
  std::vector<QuantParams> quant(g.numValues);
  std::vector<int> quantizedCopy(g.numValues, -1);  // float value -> its Quantize output
  auto paramsOf = [&](int value) { return chooseQuantParams(ranges[value].lo, ranges[value].hi); };

  for (size_t i = 0; i < g.nodes.size(); ++i) {
    Node n = g.nodes[i];
    if (!inNet(static_cast<int>(i))) {
      q.nodes.push_back(std::move(n));
      continue;
    }
    for (int& in : n.inputs) {
      if (inNet(producer[in])) continue;
      if (quantizedCopy[in] < 0) {
        Node qn;
        qn.op = OpType::Quantize;
        qn.inputs = {in};
        qn.output = q.numValues++;
        qn.net = n.net;
        qn.outQ = paramsOf(in);
        quant.push_back(qn.outQ);
        quantizedCopy[in] = qn.output;
        q.nodes.push_back(qn);
      }
      in = quantizedCopy[in];
    }
    switch (n.op) {
      case OpType::Conv: {
        const bool head =
            std::none_of(consumers[n.output].begin(), consumers[n.output].end(), inNet);
        quantizeWeights(n, quant[n.inputs[0]]);
        n.floatOutput = head;
        if (!head) n.outQ = paramsOf(n.output);
        quant[n.output] = n.outQ;
        break;
      }
      case OpType::Add:
        n.outQ = paramsOf(n.output);
        quant[n.output] = n.outQ;
        break;
      case OpType::MaxPool:
      case OpType::Upsample:
        quant[n.output] = quant[n.inputs[0]];
        break;
      default:
        throw Error(std::string("rnnet quantizer: cannot quantize op ") + opName(n.op) +
                    " inside a net");
    }
    q.nodes.push_back(std::move(n));
  }
  validateGraph(q, "quantized rnnet graph");
  return q;
}

void quantizeModelFile(const std::string& floatModelPath,
                       const std::vector<Tensor>& calibrationInputs, const std::string& outPath,
                       int threads) {
  const Model model = Model::load(floatModelPath);
  Model::fromGraph(quantizeGraph(model, calibrationInputs, threads)).save(outPath);
}

}  // namespace rig::rnnet
