// Benchmark: linear -> 8-bit sRGB of a 512x1024 RGB map, table encoder vs the direct formula
// (one pow per value, what linearToSrgb8 did before).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "pipeline/core/color.h"

namespace {

cv::Mat linearMap() {
  cv::Mat linear(512, 1024, CV_32FC3);
  cv::RNG rng(7);
  rng.fill(linear, cv::RNG::UNIFORM, 0.0, 1.2);
  return linear;
}

void BM_LinearToSrgb8Table(benchmark::State& state) {
  const cv::Mat linear = linearMap();
  for (auto _ : state) benchmark::DoNotOptimize(rig::linearToSrgb8(linear).data);
}

void BM_LinearToSrgb8Direct(benchmark::State& state) {
  const cv::Mat linear = linearMap();
  cv::Mat out(linear.size(), CV_8UC3);
  for (auto _ : state) {
    const float* in = linear.ptr<float>();
    uint8_t* dst = out.ptr<uint8_t>();
    for (size_t i = 0; i < linear.total() * 3; ++i) dst[i] = rig::linearToSrgb8Direct(in[i]);
    benchmark::DoNotOptimize(out.data);
  }
}

BENCHMARK(BM_LinearToSrgb8Direct)->Unit(benchmark::kMillisecond);  // baseline
BENCHMARK(BM_LinearToSrgb8Table)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
