// Benchmark: the image-detail transfer rig process applies to the net's enlarged reflectance at
// 512x1024 (pipeline/rnnet/image_detail.h), against the bilinear enlargement from 256x512 that
// was all the pipeline did before (its baseline: the cost the new stage adds on top).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/rnnet/image_detail.h"

namespace {

const cv::Size kFull(1024, 512), kNet(512, 256);

cv::Mat randomMap(cv::Size size, int seed) {
  cv::Mat map(size, CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(map, cv::RNG::UNIFORM, 0.0, 1.0);
  return map;
}

void BM_BilinearEnlarge(benchmark::State& state) {
  const cv::Mat small = randomMap(kNet, 1);
  cv::Mat big;
  for (auto _ : state) {
    cv::resize(small, big, kFull, 0, 0, cv::INTER_LINEAR);
    benchmark::DoNotOptimize(big.data);
  }
}

void BM_ImageDetail(benchmark::State& state) {
  const cv::Mat reflectance = randomMap(kFull, 2);
  cv::Mat image;  // the 8-bit top image, as rig process passes it
  randomMap(kFull, 3).convertTo(image, CV_8UC3, 255.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        rig::rnnet::transferImageDetail(reflectance, image, kNet.height, 1.0).data);
  }
}

BENCHMARK(BM_BilinearEnlarge)->Unit(benchmark::kMillisecond);  // baseline
BENCHMARK(BM_ImageDetail)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
