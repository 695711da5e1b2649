// RN-Net at 512x1024 side by side in one run: our int8 engine, our float path and OpenCV DNN
// fp32 on the same network from our ONNX export, same thread count (DESIGN.md budget: int8
// >= 2.5x faster than OpenCV DNN fp32).
//
// Models are random-weight exports of tools/rnnet/export.py (architecture presets "shipped"
// and "published"), generated on first run into $RIG_RNNET_BENCH_DIR (default
// <build>/rnnet_bench) with /usr/bin/python3 and Debian's python3-torch; the int8 model is
// made by our quantizer, calibrated on a smooth synthetic panorama. Threads: $RIG_BENCH_THREADS
// (default 2). OpenCV runs two ONNX graphs: "wrap" is exactly our network (wrap-around width
// padding exported as Slice/Concat), "zeropad" the same convolutions with zero padding,
// OpenCV's best case; the int8 target is checked against the faster of the two.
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

#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/quantize.h"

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

// The smooth RGB + depth pattern of the golden test, at benchmark size.
Tensor syntheticInput() {
  Tensor t = Tensor::makeFloat(kHeight, kWidth, 4);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      float* p = t.f.data() + (static_cast<size_t>(y) * kWidth + x) * 4;
      p[0] = static_cast<float>(0.5 + 0.4 * std::sin(0.07 * x + 0.13 * y));
      p[1] = static_cast<float>(0.5 + 0.4 * std::sin(0.05 * x - 0.11 * y + 1.0));
      p[2] = static_cast<float>(0.5 + 0.4 * std::cos(0.03 * x + 0.09 * y + 2.0));
      p[3] = static_cast<float>(2.0 + 1.5 * std::sin(0.021 * x) * std::cos(0.037 * y));
    }
  return t;
}

struct Arch {
  std::string name;
  std::unique_ptr<Model> floatModel, int8Model;
  cv::dnn::Net wrapNet, zeroPadNet;
  int64_t macs = 0;
  std::string error;
};

std::unique_ptr<Arch> prepare(const std::string& name, const Tensor& input) {
  auto arch = std::make_unique<Arch>();
  arch->name = name;
  const fs::path dir = benchDir();
  fs::create_directories(dir);
  const fs::path floatPath = dir / (name + ".rnnet"), int8Path = dir / (name + "_int8.rnnet");
  const fs::path wrapOnnx = dir / (name + ".onnx"), zeroOnnx = dir / (name + "_zeropad.onnx");
  if (!fs::exists(floatPath) || !fs::exists(wrapOnnx) || !fs::exists(zeroOnnx)) {
    const std::string command =
        "/usr/bin/python3 " RIG_SOURCE_DIR "/tools/rnnet/export.py --preset " + name +
        " --random 1 --out " + floatPath.string() + " --onnx " + wrapOnnx.string() +
        " --onnx-zero-pad " + zeroOnnx.string() + " --onnx-size 512x1024 2>/dev/null";
    std::fprintf(stderr, "rnnet_bench: exporting %s models: %s\n", name.c_str(), command.c_str());
    if (std::system(command.c_str()) != 0) {
      arch->error = "export failed (needs /usr/bin/python3 with python3-torch and python3-onnx)";
      return arch;
    }
  }
  arch->floatModel = std::make_unique<Model>(Model::load(floatPath.string()));
  if (!fs::exists(int8Path)) {
    std::fprintf(stderr, "rnnet_bench: quantizing %s\n", name.c_str());
    rig::rnnet::quantizeModelFile(floatPath.string(), {input}, int8Path.string(), benchThreads());
  }
  arch->int8Model = std::make_unique<Model>(Model::load(int8Path.string()));
  arch->macs = rig::rnnet::multiplyAccumulates(arch->floatModel->graph(), kHeight, kWidth);
  arch->wrapNet = cv::dnn::readNetFromONNX(wrapOnnx.string());
  arch->zeroPadNet = cv::dnn::readNetFromONNX(zeroOnnx.string());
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

void runOurs(benchmark::State& state, const Arch* arch, const Tensor* input, bool int8,
             rig::rnnet::KernelChoice kernel) {
  if (!arch->error.empty()) {
    state.SkipWithError(arch->error.c_str());
    return;
  }
  rig::rnnet::RunOptions options;
  options.threads = benchThreads();
  options.kernel = kernel;
  const Model& model = int8 ? *arch->int8Model : *arch->floatModel;
  model.runTensor(*input, options);  // warm-up: packs weights once
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    auto outputs = model.runTensor(*input, options);
    benchmark::DoNotOptimize(outputs.first.f.data());
    model.recycle(std::move(outputs));  // as OpenCV keeps its output blobs between runs
  }
  setCpuCounter(state, processCpuSeconds() - cpu0);
  setCounters(state, *arch);
}

void runOpenCv(benchmark::State& state, Arch* arch, const Tensor* input, bool zeroPad) {
  if (!arch->error.empty()) {
    state.SkipWithError(arch->error.c_str());
    return;
  }
  cv::setNumThreads(benchThreads());
  cv::dnn::Net& net = zeroPad ? arch->zeroPadNet : arch->wrapNet;
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  const int shape[] = {1, 4, kHeight, kWidth};
  cv::Mat blob(4, shape, CV_32F);
  auto* dst = blob.ptr<float>();
  const size_t plane = static_cast<size_t>(kHeight) * kWidth;
  for (size_t p = 0; p < plane; ++p)
    for (int c = 0; c < 4; ++c) dst[c * plane + p] = input->f[p * 4 + c];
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
  static const Tensor input = syntheticInput();
  static std::map<std::string, std::unique_ptr<Arch>> arches;
  const char* list = std::getenv("RIG_RNNET_BENCH_ARCHS");
  std::vector<std::string> names = {"shipped", "published"};
  if (list) names = {list};
  using rig::rnnet::KernelChoice;
  for (const std::string& name : names) {
    arches[name] = prepare(name, input);
    Arch* a = arches[name].get();
    const std::string prefix = "rnnet_512x1024/" + name + "/";
    benchmark::RegisterBenchmark((prefix + "ours_int8").c_str(), runOurs, a, &input, true,
                                 KernelChoice::Auto)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(5)
        ->UseRealTime();
    benchmark::RegisterBenchmark((prefix + "ours_int8_scalar").c_str(), runOurs, a, &input, true,
                                 KernelChoice::Scalar)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->UseRealTime();
    benchmark::RegisterBenchmark((prefix + "ours_float").c_str(), runOurs, a, &input, false,
                                 KernelChoice::Auto)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(2)
        ->UseRealTime();
    benchmark::RegisterBenchmark((prefix + "opencv_dnn_fp32_wrap").c_str(), runOpenCv, a, &input,
                                 false)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(5)
        ->UseRealTime();
    benchmark::RegisterBenchmark((prefix + "opencv_dnn_fp32_zeropad").c_str(), runOpenCv, a, &input,
                                 true)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(5)
        ->UseRealTime();
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
