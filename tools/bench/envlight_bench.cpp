// Benchmark of illumination maps: ours at 512x1024 and 32x64 against a naive reprojection.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "pipeline/core/equirect.h"
#include "pipeline/core/image_io.h"
#include "pipeline/envlight/near_field_light.h"
#include "pipeline/envlight/nearest_fill.h"

namespace {

struct Capture {
  cv::Mat linear;
  cv::Mat depth;
};

// The lrg360 bedroom when the shared data is there; else a box room of the same size, so the
// benchmark still runs on a machine with only the repository.
const Capture& capture() {
  static const Capture c = [] {
    const std::filesystem::path dir =
        std::filesystem::path(RIG_SHARED_DATA_DIR) / "lrg360/synthetic/bedroom";
    if (std::filesystem::exists(dir / "up.png") && std::filesystem::exists(dir / "depth_gt.exr")) {
      return Capture{rig::readLinearRgb((dir / "up.png").string()),
                     rig::readExr((dir / "depth_gt.exr").string())};
    }
    const rig::Equirect grid(1024, 512);
    Capture box{cv::Mat(512, 1024, CV_32FC3), cv::Mat(512, 1024, CV_32F)};
    for (int v = 0; v < 512; ++v) {
      for (int u = 0; u < 1024; ++u) {
        const Eigen::Vector3d d = grid.direction(u, v);
        const double t = 2.0 / d.cwiseAbs().maxCoeff();  // a 4 m cube around the camera
        box.depth.at<float>(v, u) = static_cast<float>(t);
        box.linear.at<cv::Vec3f>(v, u) = cv::Vec3f(0.5f + 0.5f * static_cast<float>(d.x()),
                                                   0.5f + 0.5f * static_cast<float>(d.y()),
                                                   0.5f + 0.5f * static_cast<float>(d.z()));
      }
    }
    return box;
  }();
  return c;
}

// A point 0.7 m from the camera, well inside the bedroom and the box room.
const Eigen::Vector3d kAt(0.4, 0.2, 0.55);

void BM_IlluminationMap(benchmark::State& state, bool splat) {
  const rig::envlight::NearFieldLight light(capture().linear, capture().depth);
  const cv::Size size(static_cast<int>(state.range(1)), static_cast<int>(state.range(0)));
  rig::envlight::MapOptions options;
  options.splat = splat;
  cv::Mat map;  // reused, as a caller computing many maps would
  for (auto _ : state) {
    light.illuminationMap(kAt, size, map, options);
    benchmark::DoNotOptimize(map.data);
  }
}
BENCHMARK_CAPTURE(BM_IlluminationMap, nearest, false)
    ->Args({512, 1024})
    ->Args({32, 64})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IlluminationMap, splat, true)
    ->Args({512, 1024})
    ->Args({32, 64})
    ->Unit(benchmark::kMillisecond);

// Building the light once per capture (amortised over every map at that capture).
void BM_BuildLight(benchmark::State& state) {
  for (auto _ : state) {
    rig::envlight::NearFieldLight light(capture().linear, capture().depth);
    benchmark::DoNotOptimize(light.lightCount());
  }
}
BENCHMARK(BM_BuildLight)->Unit(benchmark::kMillisecond);

// The straightforward way, as the reference Python does it: from the depth map every call,
// Equirect::pixel (double atan2/asin) per light, a z-buffer, no fill. Returns the z-buffer owners.
std::vector<uint32_t> naiveReprojection(const Capture& c, const Eigen::Vector3d& at, int w, int h) {
  const rig::Equirect source = rig::Equirect::of(c.depth);
  const rig::Equirect target(w, h);
  std::vector<double> nearest(static_cast<size_t>(w) * h, std::numeric_limits<double>::infinity());
  std::vector<uint32_t> owner(nearest.size(), rig::envlight::kNoTexel);
  for (int v = 0; v < c.depth.rows; ++v) {
    for (int u = 0; u < c.depth.cols; ++u) {
      const float d = c.depth.at<float>(v, u);
      if (!(d > 0.f)) continue;
      const Eigen::Vector3d ray = source.direction(u, v) * d - at;
      const Eigen::Vector2d p = target.pixel(ray);
      const int col = (static_cast<int>(std::lround(p.x())) + w) % w;
      const int row = std::clamp(static_cast<int>(std::lround(p.y())), 0, h - 1);
      const size_t t = static_cast<size_t>(row) * w + col;
      if (ray.squaredNorm() < nearest[t]) {
        nearest[t] = ray.squaredNorm();
        owner[t] = static_cast<uint32_t>(v * c.depth.cols + u);
      }
    }
  }
  return owner;
}

void BM_NaiveReprojectionOnly(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0));
  for (auto _ : state) {
    std::vector<uint32_t> owner = naiveReprojection(capture(), kAt, 2 * h, h);
    benchmark::DoNotOptimize(owner.data());
  }
}
BENCHMARK(BM_NaiveReprojectionOnly)->Arg(512)->Arg(32)->Unit(benchmark::kMillisecond);

// Our fill alone, on the holes the reprojection leaves at kAt.
void BM_NearestFillOnly(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0));
  const std::vector<uint32_t> owner = naiveReprojection(capture(), kAt, 2 * h, h);
  size_t empty = 0;
  for (uint32_t o : owner) empty += o == rig::envlight::kNoTexel;
  for (auto _ : state) {
    std::vector<uint32_t> nearest = rig::envlight::nearestFilledTexel(owner, 2 * h, h);
    benchmark::DoNotOptimize(nearest.data());
  }
  state.counters["empty_share"] = static_cast<double>(empty) / owner.size();
}
BENCHMARK(BM_NearestFillOnly)->Arg(512)->Arg(32)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
