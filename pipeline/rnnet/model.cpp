// Execution of an RN-Net graph: nodes in order, values freed after their last use.
#include "pipeline/rnnet/model.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/rnnet/depth_normals.h"
#include "pipeline/rnnet/model_file.h"
#include "pipeline/rnnet/ops.h"

namespace rig::rnnet {

// Per-node prepared weights for one kernel (float plans ignore the kernel).
struct Model::Plans {
  std::vector<FloatConvPlan> floatConv;
  std::vector<Int8ConvPlan> int8Conv;
};

Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

Model Model::load(const std::string& path) {
  return fromGraph(readModelFile(path));
}

Model Model::fromGraph(Graph graph) {
  Model m;
  m.info_ = validateGraph(graph, "rnnet graph");
  m.divisor_ = requiredInputDivisor(graph);
  m.lastUse_.assign(graph.numValues, -1);
  for (size_t i = 0; i < graph.nodes.size(); ++i)
    for (int in : graph.nodes[i].inputs) m.lastUse_[in] = static_cast<int>(i);
  m.graph_ = std::move(graph);
  m.plansMutex_ = std::make_unique<std::mutex>();
  m.runMutex_ = std::make_unique<std::mutex>();
  m.recycler_ = std::make_unique<TensorRecycler>();
  return m;
}

void Model::save(const std::string& path) const {
  writeModelFile(path, graph_);
}

const Model::Plans& Model::plansFor(const Int8Kernel* kernel) const {
  std::lock_guard<std::mutex> lock(*plansMutex_);
  auto& slot = plans_[kernel];
  if (!slot) {
    auto plans = std::make_unique<Plans>();
    plans->floatConv.resize(graph_.nodes.size());
    plans->int8Conv.resize(graph_.nodes.size());
    for (size_t i = 0; i < graph_.nodes.size(); ++i) {
      const Node& n = graph_.nodes[i];
      if (n.op != OpType::Conv) continue;
      if (n.quantized)
        plans->int8Conv[i] = planInt8Conv(n, info_[n.inputs[0]].q, *kernel);
      else
        plans->floatConv[i] = planFloatConv(n);
    }
    slot = std::move(plans);
  }
  return *slot;
}

std::pair<Tensor, Tensor> Model::runTensor(const Tensor& input, const RunOptions& options) const {
  if (input.channels != graph_.inputChannels || input.quantized)
    throw Error("rnnet: the input must have " + std::to_string(graph_.inputChannels) +
                " float channels");
  if (input.height <= 0 || input.width != 2 * input.height || input.height % divisor_ != 0)
    throw Error("rnnet: input size " + std::to_string(input.width) + "x" +
                std::to_string(input.height) + " must have W = 2H with H divisible by " +
                std::to_string(divisor_));
  const Int8Kernel* kernel = isInt8() ? &selectKernel(options.kernel) : nullptr;
  const Plans& plans = plansFor(kernel);
  std::lock_guard<std::mutex> runLock(*runMutex_);
  if (!pool_ || pool_->threads() != std::max(1, options.threads))
    pool_ = std::make_unique<ThreadPool>(options.threads);
  ThreadPool& pool = *pool_;
  const TensorRecycler::Scope recycling(recycler_.get());

  std::vector<Tensor> values(graph_.numValues);
  // The caller's input is read in place, not copied.
  auto value = [&](int id) -> const Tensor& { return id == graph_.input ? input : values[id]; };
  if (options.observer) options.observer(graph_.input, input);
  for (size_t i = 0; i < graph_.nodes.size(); ++i) {
    const Node& n = graph_.nodes[i];
    const Tensor& a = value(n.inputs[0]);
    Tensor out;
    switch (n.op) {
      case OpType::InputNorm:
        out = inputNorm(a, n, pool);
        break;
      case OpType::Conv:
        out = n.quantized ? convInt8(a, n, plans.int8Conv[i], pool)
                          : convFloat(a, n, plans.floatConv[i], pool);
        break;
      case OpType::MaxPool:
        out = maxPool(a, n, pool);
        break;
      case OpType::AvgPool:
        out = avgPool(a, n);
        break;
      case OpType::Upsample:
        out = upsample(a, n, pool);
        break;
      case OpType::Add:
        out = add(a, value(n.inputs[1]), n, pool, kernel);
        break;
      case OpType::Sigmoid:
        out = sigmoid(a, pool);
        break;
      case OpType::NormalizeFacing:
        out = normalizeFacing(a, n, pool);
        break;
      case OpType::Quantize:
        out = quantize(a, n, pool);
        break;
    }
    if (options.observer) options.observer(n.output, out);
    values[n.output] = std::move(out);
    for (int in : n.inputs)
      if (lastUse_[in] == static_cast<int>(i) && in != graph_.input && in != graph_.reflectance &&
          in != graph_.normal)
        recycler_->give(std::move(values[in]));
  }
  return {std::move(values[graph_.reflectance]), std::move(values[graph_.normal])};
}

Tensor makeInputTensor(const cv::Mat& rgb, const cv::Mat& depth) {
  if (rgb.type() != CV_32FC3 || depth.type() != CV_32FC1 || rgb.size() != depth.size())
    throw Error("rnnet: expects CV_32FC3 RGB and CV_32F depth of the same size");
  Tensor t = Tensor::makeFloat(rgb.rows, rgb.cols, 4);
  for (int y = 0; y < rgb.rows; ++y) {
    const auto* c = rgb.ptr<cv::Vec3f>(y);
    const auto* d = depth.ptr<float>(y);
    float* o = t.f.data() + static_cast<size_t>(y) * rgb.cols * 4;
    for (int x = 0; x < rgb.cols; ++x) {
      o[4 * x] = c[x][0];
      o[4 * x + 1] = c[x][1];
      o[4 * x + 2] = c[x][2];
      o[4 * x + 3] = std::isfinite(d[x]) ? d[x] : 0.f;  // NaN / inf depth: a hole, as 0
    }
  }
  return t;
}

namespace {

cv::Mat toMat(const Tensor& t) {
  cv::Mat m(t.height, t.width, CV_32FC3);
  std::memcpy(m.data, t.f.data(), t.f.size() * sizeof(float));
  return m;
}

}  // namespace

void Model::recycle(std::pair<Tensor, Tensor>&& outputs) const {
  recycler_->give(std::move(outputs.first));
  recycler_->give(std::move(outputs.second));
}

bool predictsSrgbReflectance(const Graph& graph) {
  const auto config = nlohmann::json::parse(graph.configJson, nullptr, false);
  return config.is_object() && config.value("reflectance", std::string()) == "srgb";
}

Prediction Model::run(const cv::Mat& rgb, const cv::Mat& depth, const RunOptions& options) const {
  auto outputs =
      runTensor(makeNetworkInput(rgb, depth, graph_.inputChannels, options.baseNormals), options);
  Prediction p{toMat(outputs.first), toMat(outputs.second)};
  recycle(std::move(outputs));
  if (predictsSrgbReflectance(graph_)) {
    p.reflectance.forEach<cv::Vec3f>([](cv::Vec3f& value, const int*) {
      for (int c = 0; c < 3; ++c) value[c] = srgbToLinear(std::clamp(value[c], 0.f, 1.f));
    });
  }
  return p;
}

}  // namespace rig::rnnet
