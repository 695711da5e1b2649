// Post-training quantization of an RN-Net float graph (min/max calibration).
#include "pipeline/rnnet/quantize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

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

constexpr int kDepthChannel = 3;  // makeNetworkInput: RGB, depth[, normals]

// The node that normalises the raw input; throws unless there is exactly one.
size_t inputNormNode(const Graph& g) {
  size_t found = g.nodes.size();
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    if (g.nodes[i].op != OpType::InputNorm) continue;
    if (found != g.nodes.size()) throw Error("rnnet quantizer: more than one input normalisation");
    found = i;
  }
  if (found == g.nodes.size()) throw Error("rnnet quantizer: no input normalisation");
  return found;
}

// The depth channel's factor for QuantizeOptions::depthMax: the largest <= 1 that brings the
// normalised depth of every calibration input and of depthMax into the other channels' range.
std::vector<float> depthScales(const Graph& g, const std::vector<Tensor>& inputs, float depthMax) {
  std::vector<float> scales(g.inputChannels, 1.0f);
  if (depthMax <= 0 || g.inputChannels <= kDepthChannel) return scales;
  const Node& norm = g.nodes[inputNormNode(g)];
  auto normalised = [&](int c, float v) { return v * norm.scale[c] + norm.shift[c]; };
  Range others, depth;
  for (const Tensor& t : inputs) {
    for (size_t i = 0; i < t.f.size(); ++i) {
      const int c = static_cast<int>(i % t.channels);
      const float v = normalised(c, t.f[i]);
      Range& r = c == kDepthChannel ? depth : others;
      r.lo = std::min(r.lo, v);
      r.hi = std::max(r.hi, v);
    }
  }
  depth.hi = std::max(depth.hi, normalised(kDepthChannel, depthMax));
  float scale = 1.0f;
  if (depth.hi > others.hi && others.hi > 0) scale = std::min(scale, others.hi / depth.hi);
  if (depth.lo < others.lo && others.lo < 0) scale = std::min(scale, others.lo / depth.lo);
  scales[kDepthChannel] = scale;
  return scales;
}

}  // namespace

Graph rescaleInputChannels(const Graph& floatGraph, const std::vector<float>& scales) {
  if (floatGraph.isInt8()) throw Error("rnnet quantizer: cannot rescale an int8 graph's input");
  if (static_cast<int>(scales.size()) != floatGraph.inputChannels)
    throw Error("rnnet quantizer: one input scale per input channel expected");
  Graph g = floatGraph;
  Node& norm = g.nodes[inputNormNode(g)];
  for (int c = 0; c < g.inputChannels; ++c) {
    if (!(scales[c] > 0)) throw Error("rnnet quantizer: input scales must be positive");
    norm.scale[c] *= scales[c];
    norm.shift[c] *= scales[c];
  }
  // The values that carry the normalised input unchanged in scale: its output and average pools
  // of it (linear, so they commute with the scaling).
  std::vector<bool> scaled(g.numValues, false);
  scaled[norm.output] = true;
  for (Node& n : g.nodes) {
    const bool fromScaled =
        std::any_of(n.inputs.begin(), n.inputs.end(), [&](int v) { return scaled[v]; });
    if (!fromScaled) continue;
    if (n.op == OpType::AvgPool) {
      scaled[n.output] = true;
    } else if (n.op == OpType::Conv && n.inputs.size() == 1 && n.cin == g.inputChannels) {
      const size_t taps = static_cast<size_t>(n.cout) * n.k * n.k;
      for (size_t t = 0; t < taps; ++t)
        for (int c = 0; c < n.cin; ++c) n.weight[t * n.cin + c] /= scales[c];
    } else {
      throw Error(std::string("rnnet quantizer: the normalised input feeds a ") + opName(n.op) +
                  " node; only convolutions and average pools can absorb an input rescaling");
    }
  }
  return g;
}

Graph quantizeGraph(const Model& originalModel, const std::vector<Tensor>& calibrationInputs,
                    const QuantizeOptions& quantizeOptions) {
  if (originalModel.graph().isInt8()) throw Error("rnnet quantizer: the model is already int8");
  if (calibrationInputs.empty()) throw Error("rnnet quantizer: no calibration inputs");
  const int threads = quantizeOptions.threads;
  const std::vector<float> scales =
      depthScales(originalModel.graph(), calibrationInputs, quantizeOptions.depthMax);
  const bool rescale = std::any_of(scales.begin(), scales.end(), [](float s) { return s != 1.0f; });
  std::optional<Model> rescaled;
  if (rescale)
    rescaled.emplace(Model::fromGraph(rescaleInputChannels(originalModel.graph(), scales)));
  const Model& floatModel = rescale ? *rescaled : originalModel;
  const Graph& g = floatModel.graph();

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
                       const QuantizeOptions& options) {
  const Model model = Model::load(floatModelPath);
  Model::fromGraph(quantizeGraph(model, calibrationInputs, options)).save(outPath);
}

}  // namespace rig::rnnet
