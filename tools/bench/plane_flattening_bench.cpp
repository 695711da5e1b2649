// Benchmark: the plane flattening rig process applies to the refined reflectance at 512x1024
// (pipeline/refine/plane_flattening.h) on a box room (four walls, floor, ceiling, a glow on the
// ceiling, fine texture), against one Gaussian blur of a full 512x1024 float map at the same
// sigma (8 px): each plane needs three blurs over its rows (residual, weight, membership), so
// the ratio is about how many full-image blurs the whole stage costs.
#include <benchmark/benchmark.h>

#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/refine/plane_flattening.h"
#include "tools/synth/box_room.h"

namespace {

constexpr int kRows = 512;

// The box room (tools/synth/box_room.h) with a glow on its ceiling and fine texture.
struct Scene {
  cv::Mat reflectance, normal, depth;
};

Scene boxScene() {
  const rig::synth::BoxRoom room = rig::synth::boxRoom(kRows);
  Scene scene{cv::Mat(kRows, 2 * kRows, CV_32FC3), room.normal, room.depth};
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      const cv::Vec3f x = room.points.at<cv::Vec3f>(v, u) - cv::Vec3f(0.8f, -1.2f, 1.0f);
      const double glow = 0.4 * std::exp(-x.dot(x));
      const double texture = 0.02 * std::sin(1.7 * u + 2.3 * v);
      scene.reflectance.at<cv::Vec3f>(v, u) =
          cv::Vec3f::all(static_cast<float>(0.5 * std::exp(glow + texture)));
    }
  }
  return scene;
}

void BM_GaussianBlur(benchmark::State& state) {
  cv::Mat map(kRows, 2 * kRows, CV_32F);
  cv::randu(map, 0.0, 1.0);
  cv::Mat out;
  for (auto _ : state) {
    cv::GaussianBlur(map, out, cv::Size(0, 0), 8.0);
    benchmark::DoNotOptimize(out.data);
  }
}

void BM_PlaneFlattening(benchmark::State& state) {
  const Scene room = boxScene();
  rig::refine::PlaneFlatteningOptions options;
  options.sigmaPixels = 8;
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        rig::refine::planeFlattening(room.reflectance, room.normal, room.depth, options, threads)
            .logField.data);
  }
}

BENCHMARK(BM_GaussianBlur)->Unit(benchmark::kMillisecond);  // baseline
BENCHMARK(BM_PlaneFlattening)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
