// Benchmark: the plane flattening rig process applies to the refined reflectance at 512x1024
// (pipeline/refine/plane_flattening.h) on a box room (four walls, floor, ceiling, a glow on the
// ceiling, fine texture), against one Gaussian blur of a full 512x1024 float map at the same
// sigma (8 px): each plane needs three blurs over its rows (residual, weight, membership), so
// the ratio is about how many full-image blurs the whole stage costs.
#include <benchmark/benchmark.h>

#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/refine/plane_flattening.h"

namespace {

constexpr int kRows = 512;

struct BoxRoom {
  cv::Mat reflectance, normal, depth;
};

// Walls at x = +-2 and z = +-2.5, the floor 1.5 m below, the ceiling 1.2 m above.
BoxRoom boxRoom() {
  const rig::Equirect grid(2 * kRows, kRows);
  BoxRoom room{cv::Mat(kRows, 2 * kRows, CV_32FC3), cv::Mat(kRows, 2 * kRows, CV_32FC3),
               cv::Mat(kRows, 2 * kRows, CV_32F)};
  const double planes[6][2] = {{0, 2.0}, {0, -2.0}, {2, 2.5}, {2, -2.5}, {1, 1.5}, {1, -1.2}};
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      double best = 1e9;
      int which = 0;
      for (int p = 0; p < 6; ++p) {
        const double along = d[static_cast<int>(planes[p][0])];
        if (along * planes[p][1] <= 0) continue;
        if (planes[p][1] / along < best) {
          best = planes[p][1] / along;
          which = p;
        }
      }
      cv::Vec3f n(0, 0, 0);
      n[static_cast<int>(planes[which][0])] = planes[which][1] > 0 ? -1.f : 1.f;
      const Eigen::Vector3d x = d * best;
      const double glow = 0.4 * std::exp(-((x - Eigen::Vector3d(0.8, -1.2, 1.0)).squaredNorm()));
      const double texture = 0.02 * std::sin(1.7 * u + 2.3 * v);
      room.reflectance.at<cv::Vec3f>(v, u) =
          cv::Vec3f::all(static_cast<float>(0.5 * std::exp(glow + texture)));
      room.normal.at<cv::Vec3f>(v, u) = n;
      room.depth.at<float>(v, u) = static_cast<float>(best);
    }
  }
  return room;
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
  const BoxRoom room = boxRoom();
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
