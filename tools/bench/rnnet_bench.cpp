// RN-Net at 512x1024 side by side in one run: our int8 engine, our float path and OpenCV DNN
// fp32 on the same network from our ONNX export, same thread count (DESIGN.md budget: int8
// >= 2.5x faster than OpenCV DNN fp32).
//
// Models are random-weight exports of tools/rnnet/export.py, generated on first run into
// $RIG_RNNET_BENCH_DIR (default <build>/rnnet_bench) with /usr/bin/python3 and Debian's
// python3-torch and python3-onnx: "shipped-model" is the architecture of the shipped model
// (its config read from the shipped float model file; v8: 7 input channels, three reflectance
// decoder pairs), "shipped" and "published" the presets of that name (one decoder pair, 4 input
// channels). The int8 model is made by our quantizer, calibrated on a smooth synthetic panorama.
// Threads: $RIG_BENCH_THREADS (default 2). OpenCV runs two ONNX graphs: "wrap" is exactly our
// network (wrap-around width padding exported as Slice/Concat), "zeropad" the same convolutions
// with zero padding, OpenCV's best case; the int8 target is checked against the faster of the two.
#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <string>

#include "pipeline/core/error.h"
#include "pipeline/rnnet/depth_normals.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/quantize.h"
#include "pipeline/rnnet/shipped_model.h"

namespace {

namespace fs = std::filesystem;
using rig::rnnet::Model;
using rig::rnnet::Tensor;

constexpr int kHeight = 512, kWidth = 1024;

int benchThreads() {
  const char* env = std::getenv("RIG_BENCH_THREADS");
  return env ? std::max(1, std::atoi(env)) : 2;
}

fs::path benchDir() {
  const char* env = std::getenv("RIG_RNNET_BENCH_DIR");
  return env ? fs::path(env) : fs::path(RIG_BINARY_DIR) / "rnnet_bench";
}

// The smooth RGB + depth pattern of the golden test, at benchmark size, as the input tensor of a
// graph with `channels` inputs (7: plus the normals from that depth).
Tensor syntheticInput(int channels) {
  cv::Mat rgb(kHeight, kWidth, CV_32FC3), depth(kHeight, kWidth, CV_32F);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      rgb.at<cv::Vec3f>(y, x) = {
          static_cast<float>(0.5 + 0.4 * std::sin(0.07 * x + 0.13 * y)),
          static_cast<float>(0.5 + 0.4 * std::sin(0.05 * x - 0.11 * y + 1.0)),
          static_cast<float>(0.5 + 0.4 * std::cos(0.03 * x + 0.09 * y + 2.0))};
      depth.at<float>(y, x) =
          static_cast<float>(2.0 + 1.5 * std::sin(0.021 * x) * std::cos(0.037 * y));
    }
  return rig::rnnet::makeNetworkInput(rgb, depth, channels);
}

struct Arch {
  std::string name;
  Tensor input;
  std::unique_ptr<Model> floatModel, int8Model;
  cv::dnn::Net wrapNet, zeroPadNet;
  int64_t macs = 0;
  std::string error;
};

// NCHW blob of an NHWC input tensor, for OpenCV.
cv::Mat blobOf(const Tensor& input) {
  const int channels = input.channels;
  const int shape[] = {1, channels, input.height, input.width};
  cv::Mat blob(4, shape, CV_32F);
  auto* dst = blob.ptr<float>();
  const size_t plane = static_cast<size_t>(input.height) * input.width;
  for (size_t p = 0; p < plane; ++p)
    for (int c = 0; c < channels; ++c) dst[c * plane + p] = input.f[p * channels + c];
  return blob;
}

// The benchmark compares like with like only if the ONNX graph is our network: prints the largest
// difference between OpenCV's reflectance and our float engine's on the benchmark input.
void reportAgreement(Arch& arch) {
  rig::rnnet::RunOptions options;
  options.threads = benchThreads();
  const Tensor ours = arch.floatModel->runTensor(arch.input, options).first;
  arch.wrapNet.setInput(blobOf(arch.input));
  const cv::Mat theirs = arch.wrapNet.forward("reflectance");
  const size_t plane = static_cast<size_t>(ours.height) * ours.width;
  double largest = 0, sum = 0;
  size_t where = 0;
  for (size_t p = 0; p < plane; ++p)
    for (int c = 0; c < ours.channels; ++c) {
      const double difference =
          std::fabs(ours.f[p * ours.channels + c] - theirs.ptr<float>()[c * plane + p]);
      sum += difference;
      if (difference > largest) largest = difference, where = p;
    }
  std::fprintf(stderr,
               "rnnet_bench: %s: reflectance, OpenCV DNN against our float engine: mean |diff| "
               "%.1e, max %.1e (row %zu, column %zu)\n",
               arch.name.c_str(), sum / (plane * ours.channels), largest, where / ours.width,
               where % ours.width);
}

std::unique_ptr<Arch> prepare(const std::string& name) {
  auto arch = std::make_unique<Arch>();
  arch->name = name;
  const fs::path dir = benchDir();
  fs::create_directories(dir);
  std::string stem = name, architecture = "--preset " + name;
  if (name == "shipped-model") {
    // Named after the model file, so shipping another model does not reuse a stale export.
    const std::string shipped = rig::rnnet::kShippedFloatModel;
    stem = fs::path(shipped).stem().string();
    try {
      architecture = "--config-from " + rig::rnnet::findShippedModel(shipped, "rnnet_bench");
    } catch (const rig::Error& error) {
      arch->error = error.what();
      return arch;
    }
  }
  const fs::path floatPath = dir / (stem + ".rnnet"), int8Path = dir / (stem + "_int8.rnnet");
  const fs::path wrapOnnx = dir / (stem + ".onnx"), zeroOnnx = dir / (stem + "_zeropad.onnx");
  if (!fs::exists(floatPath) || !fs::exists(wrapOnnx) || !fs::exists(zeroOnnx)) {
    const std::string command = "/usr/bin/python3 " RIG_SOURCE_DIR "/tools/rnnet/export.py " +
                                architecture + " --random 1 --out " + floatPath.string() +
                                " --onnx " + wrapOnnx.string() + " --onnx-zero-pad " +
                                zeroOnnx.string() + " --onnx-size 512x1024 2>/dev/null";
    std::fprintf(stderr, "rnnet_bench: exporting %s models: %s\n", name.c_str(), command.c_str());
    if (std::system(command.c_str()) != 0) {
      arch->error = "export failed (needs /usr/bin/python3 with python3-torch and python3-onnx)";
      return arch;
    }
  }
  arch->floatModel = std::make_unique<Model>(Model::load(floatPath.string()));
  arch->input = syntheticInput(arch->floatModel->graph().inputChannels);
  if (!fs::exists(int8Path)) {
    std::fprintf(stderr, "rnnet_bench: quantizing %s\n", name.c_str());
    rig::rnnet::quantizeModelFile(floatPath.string(), {arch->input}, int8Path.string(),
                                  benchThreads());
  }
  arch->int8Model = std::make_unique<Model>(Model::load(int8Path.string()));
  arch->macs = rig::rnnet::multiplyAccumulates(arch->floatModel->graph(), kHeight, kWidth);
  try {
    arch->wrapNet = cv::dnn::readNetFromONNX(wrapOnnx.string());
    arch->zeroPadNet = cv::dnn::readNetFromONNX(zeroOnnx.string());
  } catch (const cv::Exception& error) {
    arch->error = "OpenCV DNN cannot import " + wrapOnnx.string() + ": " + error.what();
    return arch;
  }
  reportAgreement(*arch);
  std::fprintf(stderr, "rnnet_bench: %s: %.3f GMAC, %.3f M parameters (BN folded)\n", name.c_str(),
               arch->macs / 1e9, rig::rnnet::parameterCount(arch->floatModel->graph()) / 1e6);
  return arch;
}

// CPU seconds used by the whole process (all threads) so far.
double processCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// The machine is shared, so besides wall time report CPU time of all threads per inference
// (less sensitive to other load; note that a runtime which spins while waiting is charged).
void setCpuCounter(benchmark::State& state, double cpuSeconds) {
  state.counters["cpu_ms_all_threads"] = 1e3 * cpuSeconds / static_cast<double>(state.iterations());
}

void setCounters(benchmark::State& state, const Arch& arch) {
  state.counters["GMAC"] = arch.macs / 1e9;
  state.counters["GOPS"] =
      benchmark::Counter(2.0 * arch.macs / 1e9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = benchThreads();
}

void runOurs(benchmark::State& state, const Arch* arch, bool int8,
             rig::rnnet::KernelChoice kernel) {
  if (!arch->error.empty()) {
    state.SkipWithError(arch->error.c_str());
    return;
  }
  rig::rnnet::RunOptions options;
  options.threads = benchThreads();
  options.kernel = kernel;
  const Model& model = int8 ? *arch->int8Model : *arch->floatModel;
  const Tensor& input = arch->input;
  model.runTensor(input, options);  // warm-up: packs weights once
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    auto outputs = model.runTensor(input, options);
    benchmark::DoNotOptimize(outputs.first.f.data());
    model.recycle(std::move(outputs));  // as OpenCV keeps its output blobs between runs
  }
  setCpuCounter(state, processCpuSeconds() - cpu0);
  setCounters(state, *arch);
}

void runOpenCv(benchmark::State& state, Arch* arch, bool zeroPad) {
  if (!arch->error.empty()) {
    state.SkipWithError(arch->error.c_str());
    return;
  }
  cv::setNumThreads(benchThreads());
  cv::dnn::Net& net = zeroPad ? arch->zeroPadNet : arch->wrapNet;
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  const cv::Mat blob = blobOf(arch->input);
  net.setInput(blob);
  std::vector<cv::Mat> outs;
  net.forward(outs, std::vector<cv::String>{"reflectance", "normal"});  // warm-up
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    net.setInput(blob);
    net.forward(outs, std::vector<cv::String>{"reflectance", "normal"});
    benchmark::DoNotOptimize(outs.data());
  }
  setCpuCounter(state, processCpuSeconds() - cpu0);
  setCounters(state, *arch);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  static std::map<std::string, std::unique_ptr<Arch>> arches;
  const char* list = std::getenv("RIG_RNNET_BENCH_ARCHS");
  std::vector<std::string> names = {"shipped-model", "shipped", "published"};
  if (list) names = {list};
  using rig::rnnet::KernelChoice;
  for (const std::string& name : names) {
    arches[name] = prepare(name);
    Arch* a = arches[name].get();
    const std::string prefix = "rnnet_512x1024/" + name + "/";
    benchmark::RegisterBenchmark((prefix + "ours_int8").c_str(), runOurs, a, true,
                                 KernelChoice::Auto)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(5)
        ->UseRealTime();
    benchmark::RegisterBenchmark((prefix + "ours_int8_scalar").c_str(), runOurs, a, true,
                                 KernelChoice::Scalar)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->UseRealTime();
    benchmark::RegisterBenchmark((prefix + "ours_float").c_str(), runOurs, a, false,
                                 KernelChoice::Auto)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(2)
        ->UseRealTime();
    benchmark::RegisterBenchmark((prefix + "opencv_dnn_fp32_wrap").c_str(), runOpenCv, a, false)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(5)
        ->UseRealTime();
    benchmark::RegisterBenchmark((prefix + "opencv_dnn_fp32_zeropad").c_str(), runOpenCv, a, true)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(5)
        ->UseRealTime();
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
