// Benchmark of `rig process` at 512x1024 on the lrg360 bedroom: the pipeline (default beside the
// half-size-start refinement) and the results writer (2 threads beside the previous serial
// writer, the named baseline), in the same run.
//
// Times are wall (UseRealTime) with the CPU time of all threads (MeasureProcessCPUTime), since
// the stages and the writer run on several threads.
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>
#include <memory>
#include <string>

#include "pipeline/core/image_io.h"
#include "pipeline/process/process.h"
#include "pipeline/process/result_writer.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/shipped_model.h"

namespace {

namespace fs = std::filesystem;

struct Inputs {
  rig::process::Capture capture;
  std::unique_ptr<rig::rnnet::Model> model;
};

const Inputs& inputs() {
  static const Inputs in = [] {
    const fs::path dir = fs::path(RIG_SHARED_DATA_DIR) / "lrg360/synthetic/bedroom";
    Inputs i;
    i.capture.top = rig::readPng((dir / "up.png").string());
    i.capture.bottom = rig::readPng((dir / "down.png").string());
    i.capture.baseline = 0.2;
    i.model = std::make_unique<rig::rnnet::Model>(rig::rnnet::Model::load(
        rig::rnnet::findShippedModel(rig::rnnet::kShippedInt8Model, "process_bench")));
    return i;
  }();
  return in;
}

// The refinement with the half-size start (1 + 2 x (25, 8)) instead of the default 3 x (25, 8).
rig::process::ProcessOptions halfSizeStartOptions() {
  rig::process::ProcessOptions o;
  o.refine.coarseLevels = 1;
  o.refine.coarseOuterIterations = 1;
  o.refine.outerIterations = 2;
  return o;
}

void BM_Process(benchmark::State& state) {
  const Inputs& in = inputs();
  const rig::process::ProcessOptions options =
      state.range(0) == 0 ? rig::process::ProcessOptions{} : halfSizeStartOptions();
  state.SetLabel(state.range(0) == 0 ? "default (baseline)" : "half-size start refinement");
  for (auto _ : state) {
    const rig::process::ProcessResult result =
        rig::process::processCapture(in.capture, in.model.get(), options);
    benchmark::DoNotOptimize(result.reflectanceRefined.data);
  }
}
BENCHMARK(BM_Process)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(2);

// All output files and the manifest; threads = 1 is the previous, serial writer.
void BM_WriteResult(benchmark::State& state) {
  static const rig::process::ProcessResult result =
      rig::process::processCapture(inputs().capture, inputs().model.get(), {});
  const fs::path dir = fs::temp_directory_path() / ("process_bench_" + std::to_string(::getpid()));
  rig::process::WriteOptions options;
  options.overwrite = true;
  options.threads = static_cast<int>(state.range(0));
  state.SetLabel(options.threads == 1 ? "1 thread (baseline)" : "threads");
  for (auto _ : state) {
    const nlohmann::json manifest = rig::process::writeProcessResult(result, dir.string(), options);
    benchmark::DoNotOptimize(manifest.size());
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_WriteResult)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
