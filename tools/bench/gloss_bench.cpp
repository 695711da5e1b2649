// Benchmark: the gloss correction rig process applies to the refined reflectance at 512x1024
// (pipeline/refine/gloss_correction.h), against one full-image equirect remap (rotateEquirect,
// its maps built and applied): the warp of the bottom image it needs is one of those, so the
// ratio is what the features and the MLP add on top.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "pipeline/core/rotate.h"
#include "pipeline/refine/gloss_correction.h"

namespace {

const cv::Size kFull(1024, 512);

cv::Mat randomMap(int type, double low, double high, int seed) {
  cv::Mat map(kFull, type);
  cv::RNG rng(seed);
  rng.fill(map, cv::RNG::UNIFORM, low, high);
  return map;
}

void BM_EquirectRemap(benchmark::State& state) {
  const cv::Mat image = randomMap(CV_32FC3, 0.0, 1.0, 1);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (auto _ : state) benchmark::DoNotOptimize(rig::rotateEquirect(image, turn).data);
}

void BM_GlossCorrection(benchmark::State& state) {
  const cv::Mat top = randomMap(CV_32FC3, 0.0, 1.0, 2);
  const cv::Mat bottom = randomMap(CV_32FC3, 0.0, 1.0, 3);
  const cv::Mat depth = randomMap(CV_32F, 1.0, 6.0, 4);
  const cv::Mat reflectance = randomMap(CV_32FC3, 0.0, 1.0, 5);
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        rig::refine::glossCorrection(top, bottom, depth, reflectance, 0.2, threads).factor.data);
  }
}

BENCHMARK(BM_EquirectRemap)->Unit(benchmark::kMillisecond);  // baseline
BENCHMARK(BM_GlossCorrection)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
