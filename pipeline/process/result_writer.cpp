// Writing a processed capture to a results folder.
#include "pipeline/process/result_writer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/checksum.h"
#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/normal_codec.h"
#include "pipeline/core/parallel_for.h"
#include "pipeline/core/ply.h"
#include "pipeline/core/point_cloud.h"
#include "pipeline/depth/depth_preview.h"
#include "pipeline/process/contact_sheet.h"

namespace rig::process {

namespace fs = std::filesystem;

namespace {

cv::Mat confidencePreview(const cv::Mat& confidence) {
  cv::Mat grey;
  confidence.convertTo(grey, CV_8U, 255.0);
  cv::Mat rgb;
  cv::Mat channels[] = {grey, grey, grey};
  cv::merge(channels, 3, rgb);
  return rgb;
}

// Seconds per stage, wall or CPU (all threads), and their total.
nlohmann::json stageTimes(const ProcessResult& result, bool cpu) {
  nlohmann::json times = nlohmann::json::object();
  double total = 0;
  for (const StageTime& t : result.times) {
    const double seconds = cpu ? t.cpuSeconds : t.seconds;
    times[t.stage] = seconds;
    total += seconds;
  }
  times["total"] = total;
  return times;
}

nlohmann::json qualityIndicators(const ProcessResult& result) {
  const cv::Mat& measured = result.depth.measured;
  const double measuredShare =
      measured.empty() ? 0.0 : cv::countNonZero(measured) / static_cast<double>(measured.total());
  const double validShare =
      cv::countNonZero(result.depth.depth > 0) / static_cast<double>(result.depth.depth.total());
  nlohmann::json q;
  q["depth_valid_share"] = validShare;
  q["depth_measured_share"] = measuredShare;
  q["depth_mean_confidence"] = cv::mean(result.depth.confidence)[0];
  q["disparity_range_rows"] = result.depth.disparities;
  q["normal_source"] = result.normalSource;
  q["manhattan_yaw_deg"] = result.manhattanYawDegrees;
  q["manhattan_snapped_share"] = result.manhattanShare;
  q["shading_probes"] = result.shadingStats.probes;
  q["shading_fallback_pixels"] = result.shadingStats.fallbackPixels;
  q["shading_sheet_lights"] = result.shadingStats.sheetLights;
  q["floor_height_m"] = result.floorReflection.floorHeight;
  q["floor_reflection_gain"] = result.floorReflection.gain;
  q["floor_reflection_share"] = result.floorReflection.reflectedShare;
  if (!result.gloss.factor.empty()) {
    q["gloss_darkened_share"] = result.gloss.darkenedShare;
    q["gloss_mean_factor"] = result.gloss.meanFactor;
  }
  if (!result.flattening.logField.empty()) {
    q["flattened_planes"] = result.flattening.planes;
    q["flattened_share"] = result.flattening.planeShare;
    q["flattening_region_share"] = result.flattening.regionShare;
  }
  if (!result.refineEnergy.empty()) {
    q["refine_energy_start"] = result.refineEnergy.front();
    q["refine_energy_end"] = result.refineEnergy.back();
    q["refine_data_share"] = result.refineDataShare;
  }
  return q;
}

// One output file: its name in the folder and how to produce it at a given path.
struct Output {
  std::string name;
  std::function<void(const std::string& path)> write;
};

// The 8-bit previews, computed once and shared by their PNG files and the contact sheet.
struct Previews {
  cv::Mat top, depth, confidence, normal, reflectance, reflectanceRefined, shading;
  std::vector<cv::Mat> maps, composites;
};

// Runs the jobs on `threads` threads, one at a time each (they are few and coarse), and
// rethrows the first failure.
void runJobs(const std::vector<std::function<void()>>& jobs, int threads) {
  parallelFor(static_cast<int>(jobs.size()), threads, 1, [&](int i) { jobs[i](); });
}

Previews makePreviews(const ProcessResult& result, int threads) {
  Previews p;
  p.maps.resize(result.probes.size());
  p.composites.resize(result.probes.size());
  std::vector<std::function<void()>> jobs = {
      [&] { p.top = linearToSrgb8(result.topLinear); },
      [&] { p.depth = depth::depthPreview(result.depth.depth); },
      [&] { p.confidence = confidencePreview(result.depth.confidence); },
      [&] { p.normal = encodeNormalPng(result.normal); },
      [&] { p.reflectance = linearToSrgb8(result.reflectanceCoarse); },
      [&] { p.reflectanceRefined = linearToSrgb8(result.reflectanceRefined); },
      [&] { p.shading = hdrPreview(result.shadingRefined); },
  };
  for (size_t i = 0; i < result.probes.size(); ++i) {
    jobs.push_back([&, i] { p.maps[i] = hdrPreview(result.probes[i].map); });
    jobs.push_back([&, i] { p.composites[i] = linearToSrgb8(result.probes[i].composite); });
  }
  runJobs(jobs, threads);
  return p;
}

std::string probeLocation(const ProbeResult& probe) {
  char where[96];
  std::snprintf(where, sizeof where, "(%.2f, %.2f, %.2f) m", probe.point.x(), probe.point.y(),
                probe.point.z());
  return where;
}

// Every file but manifest.json, the slowest to encode first so the threads finish together.
std::vector<Output> outputsOf(const ProcessResult& result, const Previews& previews) {
  const auto exr = [](const cv::Mat& image) {
    return [&image](const std::string& path) { writeExr(path, image); };
  };
  // Dense float maps that ZIP cannot shrink (the light maps and depth do shrink, 1.5-4x).
  const auto denseExr = [](const cv::Mat& image) {
    return [&image](const std::string& path) { writeExr(path, image, ExrCompression::None); };
  };
  const auto png = [](const cv::Mat& image) {
    return [&image](const std::string& path) { writePng(path, image); };
  };
  std::vector<Output> outputs = {
      {"preview.png",
       [&](const std::string& path) {
         std::vector<Tile> tiles = {
             {"top (input)", previews.top},
             {"depth", previews.depth},
             {"depth confidence", previews.confidence},
             {"normal (" + result.normalSource + ")", previews.normal},
             {"reflectance (coarse)", previews.reflectance},
             {"reflectance (refined)", previews.reflectanceRefined},
             {"shading (refined)", previews.shading},
         };
         for (size_t i = 0; i < result.probes.size(); ++i) {
           const std::string where = probeLocation(result.probes[i]);
           tiles.push_back({"light at " + where, previews.maps[i]});
           tiles.push_back({"spheres at " + where, previews.composites[i]});
         }
         writePng(path, contactSheet(tiles));
       }},
      {"points.ply",
       [&](const std::string& path) {
         writePly(path, pointCloudFromDepth(result.depth.depth, result.topLinear));
       }},
      {"normal.exr", denseExr(result.normal)},
      {"reflectance.exr", denseExr(result.reflectanceCoarse)},
      {"reflectance_refined.exr", denseExr(result.reflectanceRefined)},
      {"shading_initial.exr", denseExr(result.shadingInitial)},
      {"shading.exr", denseExr(result.shadingRefined)},
  };
  for (size_t i = 0; i < result.probes.size(); ++i) {
    outputs.push_back({"light_" + std::to_string(i) + ".exr", exr(result.probes[i].map)});
  }
  if (!result.floorReflection.reflection.empty()) {
    outputs.push_back({"floor_reflection.exr", denseExr(result.floorReflection.reflection)});
  }
  if (!result.gloss.factor.empty()) {
    outputs.push_back({"gloss_factor.exr", exr(result.gloss.factor)});
  }
  if (!result.flattening.logField.empty()) {
    cv::Mat factor;
    cv::exp(result.flattening.logField, factor);
    // Made here, so held by value (the other outputs refer to the result's own maps).
    outputs.push_back(
        {"plane_flattening.exr", [factor](const std::string& path) { writeExr(path, factor); }});
  }
  outputs.push_back({"depth.exr", exr(result.depth.depth)});
  outputs.push_back({"confidence.exr", exr(result.depth.confidence)});
  outputs.push_back({"normal.png", png(previews.normal)});
  outputs.push_back({"reflectance.png", png(previews.reflectance)});
  outputs.push_back({"reflectance_refined.png", png(previews.reflectanceRefined)});
  for (size_t i = 0; i < result.probes.size(); ++i) {
    outputs.push_back({"insert_" + std::to_string(i) + ".png", png(previews.composites[i])});
    outputs.push_back({"light_" + std::to_string(i) + ".png", png(previews.maps[i])});
  }
  outputs.push_back({"depth.png", png(previews.depth)});
  outputs.push_back({"shading.png", png(previews.shading)});
  return outputs;
}

void writeAll(const ProcessResult& result, const fs::path& dir, int threads,
              nlohmann::json& manifest) {
  const auto started = std::chrono::steady_clock::now();
  const std::clock_t cpuStarted = std::clock();  // all threads of the process
  const Previews previews = makePreviews(result, threads);
  const std::vector<Output> outputs = outputsOf(result, previews);
  std::vector<std::function<void()>> jobs;
  for (const Output& output : outputs) {
    jobs.push_back([&] { output.write((dir / output.name).string()); });
  }
  runJobs(jobs, threads);

  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::vector<std::string> sums(names.size());
  jobs.clear();
  for (size_t i = 0; i < names.size(); ++i) {
    jobs.push_back([&, i] { sums[i] = sha256OfFile((dir / names[i]).string()); });
  }
  runJobs(jobs, threads);
  nlohmann::json files = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) files[names[i]] = sums[i];

  nlohmann::json probes = nlohmann::json::array();
  for (size_t i = 0; i < result.probes.size(); ++i) {
    const ProbeResult& probe = result.probes[i];
    const std::string index = std::to_string(i);
    probes.push_back({{"index", i},
                      {"point", {probe.point.x(), probe.point.y(), probe.point.z()}},
                      {"sphere_radius", probe.radius},
                      {"map", "light_" + index + ".exr"},
                      {"insert", "insert_" + index + ".png"}});
  }
  manifest["probes"] = probes;
  manifest["seconds"] = stageTimes(result, false);
  manifest["cpu_seconds"] = stageTimes(result, true);
  // Everything written but the manifest itself; not part of "total", which sums the stages.
  manifest["seconds"]["write"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  manifest["cpu_seconds"]["write"] =
      static_cast<double>(std::clock() - cpuStarted) / CLOCKS_PER_SEC;
  manifest["quality"] = qualityIndicators(result);
  manifest["files"] = files;
  const std::string manifestPath = (dir / "manifest.json").string();
  writeAtomically(manifestPath, [&](const std::string& temp) {
    std::ofstream out(temp);
    out << manifest.dump(2) << "\n";
    out.flush();
    if (!out) throw Error(manifestPath + ": write failed");
  });
}

// --overwrite replaces an earlier result (or an empty folder), never any folder: a mistyped
// --out with --overwrite must not delete someone's files.
void requireReplaceable(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error(dir.string() +
                ": exists and is not a folder; --overwrite replaces only an "
                "earlier result folder");
  }
  if (!fs::is_empty(dir, ec) && !fs::exists(dir / "manifest.json", ec)) {
    throw Error(dir.string() +
                ": exists and holds no manifest.json, so it is not an earlier "
                "result; --overwrite replaces only those");
  }
}

}  // namespace

void checkResultDirectory(const std::string& dirPath, bool overwrite) {
  const fs::path dir = fs::path(dirPath).lexically_normal();
  std::error_code ec;
  if (fs::exists(dir, ec) && !overwrite) {
    throw Error(dir.string() + ": already exists (choose another --out or pass --overwrite)");
  }
  if (fs::exists(dir, ec)) requireReplaceable(dir);
  fs::path parent = dir.parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::is_directory(parent, ec))
    throw Error(dir.string() + ": folder " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK) != 0) {
    throw Error(dir.string() + ": folder " + parent.string() + " is not writable");
  }
}

nlohmann::json writeProcessResult(const ProcessResult& result, const std::string& dirPath,
                                  const WriteOptions& options) {
  const fs::path dir = fs::path(dirPath).lexically_normal();
  std::error_code ec;
  if (fs::exists(dir, ec) && !options.overwrite) {
    throw Error(dir.string() + ": already exists (choose another --out or pass --overwrite)");
  }
  if (fs::exists(dir, ec)) requireReplaceable(dir);
  nlohmann::json manifest = options.manifest;
  writeFolderAtomically(
      dir.string(),
      [&](const std::string& partial) {
        writeAll(result, partial, std::max(1, options.threads), manifest);
      },
      ExistingFolder::kReplace);
  return manifest;
}

}  // namespace rig::process
