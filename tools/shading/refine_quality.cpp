// Reflectance sMSE before and after refinement on rig synth folders, from a degraded start.
//
//   refine_quality [--normals gt|depth] [--pull MU] [--outer N] [--tv N] [--cg N] DIR...
//
// Per folder: R0 = degradedReflectance(GT reflectance, GT shading), S0 = the fast shading map
// (GT depth, chosen normals, top.exr as the light), then refineIntrinsics(top, R0, S0). Prints
// sMSE (DESIGN.md metric, sRGB values in [0, 1]) of R0 and of the refined R, full and mid,
// the time of the refinement and the energy at each outer iteration.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "pipeline/core/color.h"
#include "pipeline/core/depth_normals.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/refine/refine.h"
#include "pipeline/shading/shading_map.h"
#include "tools/eval/metrics.h"
#include "tools/shading/degraded_reflectance.h"

namespace {

cv::Mat srgbFloat(const cv::Mat& linear) {
  cv::Mat out(linear.size(), CV_32FC3);
  for (int v = 0; v < linear.rows; ++v) {
    const auto* in = linear.ptr<cv::Vec3f>(v);
    auto* o = out.ptr<cv::Vec3f>(v);
    for (int u = 0; u < linear.cols; ++u) {
      for (int c = 0; c < 3; ++c) o[u][c] = rig::linearToSrgb(std::clamp(in[u][c], 0.f, 1.f));
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) try {
  std::string normalsFrom = "gt";
  rig::refine::RefineOptions options;
  std::vector<std::string> dirs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw rig::Error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--normals")
      normalsFrom = next();
    else if (a == "--pull")
      options.pull = std::stof(next());
    else if (a == "--outer")
      options.outerIterations = std::stoi(next());
    else if (a == "--tv")
      options.tvIterations = std::stoi(next());
    else if (a == "--cg")
      options.cgIterations = std::stoi(next());
    else if (a == "--balance")
      options.tvStepBalance = std::stof(next());
    else if (a == "--lambda1")
      options.lambdaReflectance = std::stof(next());
    else if (a == "--lambda2")
      options.lambdaShading = std::stof(next());
    else
      dirs.push_back(a);
  }
  using rig::eval::Region;
  std::printf(
      "| scene | sMSE R0 full | refined full | R0 mid | refined mid | refine ms | energy |\n"
      "|---|---|---|---|---|---|---|\n");
  double sums[4] = {0, 0, 0, 0};
  for (const std::string& dir : dirs) {
    const cv::Mat top = rig::readExr(dir + "/top.exr");
    const cv::Mat depth = rig::readExr(dir + "/depth.exr");
    const cv::Mat gtShading = rig::readExr(dir + "/shading.exr");
    const cv::Mat gtReflectance = rig::readExr(dir + "/reflectance.exr");
    const cv::Mat normals =
        normalsFrom == "gt" ? rig::readExr(dir + "/normal.exr") : rig::normalsFromDepth(depth);
    const cv::Mat r0 = rig::shading::degradedReflectance(gtReflectance, gtShading, 1);
    const cv::Mat s0 = rig::shading::shadingMap(top, depth, normals);
    const auto start = std::chrono::steady_clock::now();
    const rig::refine::RefineResult result = rig::refine::refineIntrinsics(top, r0, s0, options);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const cv::Mat gt = srgbFloat(gtReflectance);
    const double row[4] = {
        rig::eval::reflectanceSmse(srgbFloat(r0), gt, Region::Full),
        rig::eval::reflectanceSmse(srgbFloat(result.reflectance), gt, Region::Full),
        rig::eval::reflectanceSmse(srgbFloat(r0), gt, Region::Mid),
        rig::eval::reflectanceSmse(srgbFloat(result.reflectance), gt, Region::Mid)};
    std::printf("| %s | %.5f | %.5f | %.5f | %.5f | %.0f |", dir.c_str(), row[0], row[1], row[2],
                row[3], ms);
    for (double e : result.energy) std::printf(" %.1f", e);
    std::printf(" |\n");
    for (int k = 0; k < 4; ++k) sums[k] += row[k];
  }
  const double n = static_cast<double>(dirs.size());
  std::printf("| mean | %.5f | %.5f | %.5f | %.5f | | |\n", sums[0] / n, sums[1] / n, sums[2] / n,
              sums[3] / n);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "refine_quality: %s\n", e.what());
  return 1;
}
