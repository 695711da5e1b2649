// Measures the fast shading map against brute force and against rig synth's ground truth.
//
//   shading_quality [--normals gt|depth] [--samples N] [--exact-height H] [--spacing S]
//                   [--map-height M] [--light-height L] [--sheet N] [--sheet-ratio R] DIR...
//
// For each rig synth folder (top.exr, depth.exr, normal.exr, shading.exr, reflectance.exr) it
// prints one Markdown row: time of the fast map, its relative L1 error against the exact sum
// over a full-resolution light (exact-height x 2 exact-height map, default the image height) at
// N random pixels, and against shading.exr over all non-emitting pixels: relative L1 error
// as is, and after one least-squares scale s (the scale of the light is arbitrary in practice).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "pipeline/core/depth_normals.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/point_cloud.h"
#include "pipeline/shading/exact_shading.h"
#include "pipeline/shading/shading_map.h"
#include "tools/cli/options.h"

namespace {

struct Args {
  std::string normals = "gt";
  int samples = 200;
  int exactHeight = 0;
  rig::shading::ShadingOptions options;
  std::vector<std::string> dirs;
};

Args parse(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw rig::Error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--normals")
      args.normals = next();
    else if (a == "--samples")
      args.samples = static_cast<int>(rig::cli::parseInteger(next(), a));
    else if (a == "--exact-height")
      args.exactHeight = static_cast<int>(rig::cli::parseInteger(next(), a));
    else if (a == "--spacing")
      args.options.probeSpacing = static_cast<int>(rig::cli::parseInteger(next(), a));
    else if (a == "--map-height")
      args.options.probeMapHeight = static_cast<int>(rig::cli::parseInteger(next(), a));
    else if (a == "--light-height")
      args.options.lightHeight = static_cast<int>(rig::cli::parseInteger(next(), a));
    else if (a == "--projection-height")
      args.options.projectionHeight = static_cast<int>(rig::cli::parseInteger(next(), a));
    else if (a == "--sheet")
      args.options.light.sheetLightsPerEdge = static_cast<int>(rig::cli::parseInteger(next(), a));
    else if (a == "--sheet-angle")
      args.options.light.sheetMaxRayAngleDegrees =
          static_cast<float>(rig::cli::parseNumber(next(), a));
    else if (a == "--sheet-ratio")
      args.options.light.sheetDepthRatio = static_cast<float>(rig::cli::parseNumber(next(), a));
    else if (a == "--threads")
      args.options.threads = static_cast<int>(rig::cli::parseInteger(next(), a));
    else
      args.dirs.push_back(a);
  }
  return args;
}

// A pixel is scored where depth and normal exist and the surface is not an emitter
// (rig synth gives emitters reflectance 1 and their emission as shading).
bool scored(const cv::Mat& depth, const cv::Mat& normals, const cv::Mat& reflectance, int u,
            int v) {
  const cv::Vec3f n = normals.at<cv::Vec3f>(v, u);
  const cv::Vec3f r = reflectance.at<cv::Vec3f>(v, u);
  return depth.at<float>(v, u) > 0.f && n.dot(n) > 0.25f &&
         !(r[0] > 0.999f && r[1] > 0.999f && r[2] > 0.999f);
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse(argc, argv);
  std::printf(
      "| scene | fast ms (wall / cpu) | fallback px | vs exact rel L1 | exact vs GT rel L1 | fast "
      "vs GT "
      "rel L1 | fast vs GT rel L1 (s) | s |\n|---|---|---|---|---|---|---|---|\n");
  double sums[5] = {0, 0, 0, 0, 0};
  for (const std::string& dir : args.dirs) {
    const cv::Mat top = rig::readExr(dir + "/top.exr");
    const cv::Mat depth = rig::readExr(dir + "/depth.exr");
    const cv::Mat gt = rig::readExr(dir + "/shading.exr");
    const cv::Mat reflectance = rig::readExr(dir + "/reflectance.exr");
    const cv::Mat normals =
        args.normals == "gt" ? rig::readExr(dir + "/normal.exr") : rig::normalsFromDepth(depth);
    rig::shading::ShadingStats stats;
    const std::clock_t cpuStart = std::clock();
    const auto start = std::chrono::steady_clock::now();
    const cv::Mat fast = rig::shading::shadingMap(top, depth, normals, args.options, &stats);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const double cpuMs = 1000.0 * static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC;

    // Brute force at random scored pixels.
    const int exactHeight = args.exactHeight > 0 ? args.exactHeight : depth.rows;
    // The brute force sees the same model: the full cloud, with the same occlusion sheet.
    const rig::envlight::NearFieldLight light(top, depth, args.options.light);
    const cv::Mat points = rig::pointMapFromDepth(depth);
    std::mt19937 random(12345);
    double errFast = 0, errExactGt = 0, sumExact = 0, sumGtSampled = 0;
    int taken = 0;
    for (int attempt = 0; taken < args.samples && attempt < 100 * args.samples; ++attempt) {
      const int u = static_cast<int>(random() % depth.cols);
      const int v = static_cast<int>(random() % depth.rows);
      if (!scored(depth, normals, reflectance, u, v)) continue;
      const cv::Vec3f p = points.at<cv::Vec3f>(v, u);
      const cv::Vec3f n = normals.at<cv::Vec3f>(v, u);
      const Eigen::Vector3f exact = rig::shading::exactShading(
          light, Eigen::Vector3f(p[0], p[1], p[2]), Eigen::Vector3f(n[0], n[1], n[2]).normalized(),
          cv::Size(2 * exactHeight, exactHeight));
      const cv::Vec3f f = fast.at<cv::Vec3f>(v, u);
      const cv::Vec3f g = gt.at<cv::Vec3f>(v, u);
      for (int c = 0; c < 3; ++c) {
        errFast += std::fabs(f[c] - exact[c]);
        errExactGt += std::fabs(exact[c] - g[c]);
        sumExact += exact[c];
        sumGtSampled += g[c];
      }
      ++taken;
    }
    // Against ground truth over every scored pixel.
    double err = 0, sumGt = 0, fg = 0, ff = 0;
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        if (!scored(depth, normals, reflectance, u, v)) continue;
        const cv::Vec3f f = fast.at<cv::Vec3f>(v, u);
        const cv::Vec3f g = gt.at<cv::Vec3f>(v, u);
        for (int c = 0; c < 3; ++c) {
          err += std::fabs(f[c] - g[c]);
          sumGt += g[c];
          fg += static_cast<double>(f[c]) * g[c];
          ff += static_cast<double>(f[c]) * f[c];
        }
      }
    }
    const double s = ff > 0 ? fg / ff : 0;
    double errScaled = 0;
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        if (!scored(depth, normals, reflectance, u, v)) continue;
        const cv::Vec3f f = fast.at<cv::Vec3f>(v, u);
        const cv::Vec3f g = gt.at<cv::Vec3f>(v, u);
        for (int c = 0; c < 3; ++c) errScaled += std::fabs(s * f[c] - g[c]);
      }
    }
    const double row[5] = {errFast / sumExact, errExactGt / sumGtSampled, err / sumGt,
                           errScaled / sumGt, s};
    std::printf("| %s | %.0f / %.0f | %d | %.4f | %.4f | %.4f | %.4f | %.3f |\n", dir.c_str(), ms,
                cpuMs, stats.fallbackPixels, row[0], row[1], row[2], row[3], row[4]);
    for (int k = 0; k < 5; ++k) sums[k] += row[k];
  }
  const double n = static_cast<double>(args.dirs.size());
  std::printf("| mean | | | %.4f | %.4f | %.4f | %.4f | %.3f |\n", sums[0] / n, sums[1] / n,
              sums[2] / n, sums[3] / n, sums[4] / n);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "shading_quality: %s\n", e.what());
  return 1;
}
