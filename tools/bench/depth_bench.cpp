// Benchmark of the depth stage: our SGM against OpenCV StereoSGBM, side by side in one run.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/image_io.h"
#include "pipeline/depth/depth_estimation.h"
#include "tests/depth/synthetic_pair.h"

namespace {

struct Pair {
  cv::Mat top, bottom;
};

// The lrg360 bedroom when the shared data is there, else the ray-traced test room, scaled to
// `height` rows.
const Pair& pairOfHeight(int height) {
  static std::map<int, Pair> cache;
  auto found = cache.find(height);
  if (found != cache.end()) return found->second;
  const std::filesystem::path dir =
      std::filesystem::path(RIG_SHARED_DATA_DIR) / "lrg360/synthetic/bedroom";
  Pair full;
  if (std::filesystem::exists(dir / "up.png") && std::filesystem::exists(dir / "down.png")) {
    full = {rig::readPng((dir / "up.png").string()), rig::readPng((dir / "down.png").string())};
  } else {
    const auto room = rig::depth::testing::renderSyntheticPair(512, 0.2);
    full = {room.top, room.bottom};
  }
  Pair scaled;
  const cv::Size size(2 * height, height);
  cv::resize(full.top, scaled.top, size, 0, 0, cv::INTER_AREA);
  cv::resize(full.bottom, scaled.bottom, size, 0, 0, cv::INTER_AREA);
  return cache.emplace(height, scaled).first->second;
}

// Args: image height, OpenCV worker threads (cv::parallel_for_ serves both matchers).
void runMatcher(benchmark::State& state, rig::depth::Matcher matcher) {
  const Pair& pair = pairOfHeight(static_cast<int>(state.range(0)));
  const int previousThreads = cv::getNumThreads();
  cv::setNumThreads(static_cast<int>(state.range(1)));
  rig::depth::DepthOptions options;
  options.matcher = matcher;
  for (auto _ : state) {
    rig::depth::DepthResult result = rig::depth::estimateDepth(pair.top, pair.bottom, 0.2, options);
    benchmark::DoNotOptimize(result.depth.data);
  }
  cv::setNumThreads(previousThreads);
  state.counters["pixels/s"] = benchmark::Counter(static_cast<double>(pair.top.total()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

void BM_OurSgm(benchmark::State& state) {
  runMatcher(state, rig::depth::Matcher::Sgm);
}
void BM_StereoSgbm(benchmark::State& state) {
  runMatcher(state, rig::depth::Matcher::Sgbm);
}

// Interleaved so the two matchers of one size run back to back under the same machine load;
// CPU time is that of the whole process (all worker threads), wall time is the real time.
BENCHMARK(BM_OurSgm)
    ->Args({512, 2})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_StereoSgbm)
    ->Args({512, 2})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_OurSgm)
    ->Args({256, 2})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_StereoSgbm)
    ->Args({256, 2})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_OurSgm)
    ->Args({512, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_StereoSgbm)
    ->Args({512, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
