// Illumination-map quality against rig synth probes: ours (nearest, splat) vs the naive map.
//
//   envlight_quality pick --depth DEPTH.exr [--count N] [--seed S]
//       prints N points in free space >= 0.5 m from the camera, "x,y,z;x,y,z;..." for
//       rig synth --probe;
//   envlight_quality score [--sheet N] [--sheet-ratio R] DIR...
//       for every probe of every rig synth folder, PSNR (DESIGN.md metric) of the naive map (the
//       top image itself, as a single distant environment), of ours and of ours with splats, as
//       a Markdown table, then the means.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/envlight/near_field_light.h"
#include "tools/cli/options.h"
#include "tools/eval/metrics.h"

namespace {

int pick(const std::string& depthPath, int count, unsigned seed) {
  const cv::Mat depth = rig::readExr(depthPath);
  const rig::Equirect grid = rig::Equirect::of(depth);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int attempt = 0; attempt < 100000 && static_cast<int>(points.size()) < count; ++attempt) {
    // Directions within 40 deg of the horizon; the point lies on the visible segment of the
    // camera ray, so it is in free space, and at least 0.3 m in front of the surface it hits.
    const int u = static_cast<int>(unit(random) * depth.cols);
    const double lat = (unit(random) - 0.5) * 80.0 * M_PI / 180.0;
    const int v = std::clamp(static_cast<int>(std::lround(grid.row(lat))), 0, depth.rows - 1);
    const double d = depth.at<float>(v, u);
    if (!(d > 0.0)) continue;
    const double distance = 0.5 + unit(random) * (0.7 * d - 0.5);
    if (distance < 0.5 || distance > d - 0.3) continue;
    points.push_back(grid.direction(u, v) * distance);
  }
  for (size_t i = 0; i < points.size(); ++i) {
    std::printf("%s%.3f,%.3f,%.3f", i ? ";" : "", points[i].x(), points[i].y(), points[i].z());
  }
  std::printf("\n");
  return points.size() == static_cast<size_t>(count) ? 0 : 1;
}

int score(const std::vector<std::string>& dirs, const rig::envlight::CloudOptions& cloud) {
  std::printf("| scene | point (m) | dist (m) | naive PSNR | ours PSNR | ours+splat PSNR |\n");
  std::printf("|---|---|---|---|---|---|\n");
  double sumNaive = 0, sumOurs = 0, sumSplat = 0;
  int n = 0;
  for (const std::string& dir : dirs) {
    std::ifstream file(dir + "/scene.json");
    if (!file) throw rig::Error(dir + "/scene.json: cannot read");
    const nlohmann::json scene = nlohmann::json::parse(file);
    const cv::Mat top = rig::readExr(dir + "/top.exr");
    const cv::Mat depth = rig::readExr(dir + "/depth.exr");
    const rig::envlight::NearFieldLight light(top, depth, cloud);
    for (const auto& probe : scene.at("probes")) {
      const cv::Mat truth = rig::readExr(dir + "/" + probe.at("file").get<std::string>());
      const Eigen::Vector3d at(probe.at("position")[0], probe.at("position")[1],
                               probe.at("position")[2]);
      cv::Mat naive = top;
      if (naive.size() != truth.size()) cv::resize(top, naive, truth.size(), 0, 0, cv::INTER_AREA);
      rig::envlight::MapOptions splat;
      splat.splat = true;
      const double pNaive = rig::eval::illuminationPsnr(naive, truth);
      const double pOurs =
          rig::eval::illuminationPsnr(light.illuminationMap(at, truth.size()), truth);
      const double pSplat =
          rig::eval::illuminationPsnr(light.illuminationMap(at, truth.size(), splat), truth);
      std::printf("| seed %d | (%.2f, %.2f, %.2f) | %.2f | %.2f | %.2f | %.2f |\n",
                  scene.at("seed").get<int>(), at.x(), at.y(), at.z(), at.norm(), pNaive, pOurs,
                  pSplat);
      sumNaive += pNaive;
      sumOurs += pOurs;
      sumSplat += pSplat;
      ++n;
    }
  }
  if (n > 0) {
    std::printf("| **mean of %d** | | | %.2f | %.2f | %.2f |\n", n, sumNaive / n, sumOurs / n,
                sumSplat / n);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.size() >= 3 && args[0] == "pick" && args[1] == "--depth") {
      int count = 4;
      unsigned seed = 1;
      for (size_t i = 3; i + 1 < args.size(); i += 2) {
        if (args[i] == "--count")
          count = static_cast<int>(rig::cli::parseInteger(args[i + 1], "--count"));
        if (args[i] == "--seed")
          seed = static_cast<unsigned>(rig::cli::parseInteger(args[i + 1], "--seed"));
      }
      return pick(args[2], count, seed);
    }
    if (args.size() >= 2 && args[0] == "score") {
      rig::envlight::CloudOptions cloud;
      size_t first = 1;
      while (first < args.size() && args[first].rfind("--", 0) == 0) {
        if (first + 1 >= args.size()) throw rig::Error(args[first] + " needs a value");
        const std::string& value = args[first + 1];
        if (args[first] == "--sheet") {
          cloud.sheetLightsPerEdge = static_cast<int>(rig::cli::parseInteger(value, args[first]));
        } else if (args[first] == "--sheet-ratio") {
          cloud.sheetDepthRatio = static_cast<float>(rig::cli::parseNumber(value, args[first]));
        } else {
          throw rig::Error("unknown option " + args[first]);
        }
        first += 2;
      }
      if (first >= args.size()) throw rig::Error("score needs at least one rig synth folder");
      return score(std::vector<std::string>(args.begin() + first, args.end()), cloud);
    }
    std::cerr << "usage: envlight_quality pick --depth DEPTH.exr [--count N] [--seed S]\n"
                 "       envlight_quality score [--sheet N] [--sheet-ratio R] SYNTH_DIR...\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "envlight_quality: " << e.what() << "\n";
    return 1;
  }
}
