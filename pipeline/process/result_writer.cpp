// Writing a processed capture to a results folder.
#include "pipeline/process/result_writer.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/checksum.h"
#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/normal_codec.h"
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

nlohmann::json stageTimes(const ProcessResult& result) {
  nlohmann::json times = nlohmann::json::object();
  double total = 0;
  for (const StageTime& t : result.times) {
    times[t.stage] = t.seconds;
    total += t.seconds;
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
  q["shading_probes"] = result.shadingStats.probes;
  q["shading_fallback_pixels"] = result.shadingStats.fallbackPixels;
  if (!result.refineEnergy.empty()) {
    q["refine_energy_start"] = result.refineEnergy.front();
    q["refine_energy_end"] = result.refineEnergy.back();
  }
  return q;
}

void writeAll(const ProcessResult& result, const fs::path& dir, nlohmann::json& manifest) {
  auto at = [&](const std::string& name) { return (dir / name).string(); };
  const cv::Mat& depth = result.depth.depth;
  writeExr(at("depth.exr"), depth);
  writePng(at("depth.png"), depth::depthPreview(depth));
  writeExr(at("confidence.exr"), result.depth.confidence);
  writePly(at("points.ply"), pointCloudFromDepth(depth, result.topLinear));
  writeExr(at("normal.exr"), result.normal);
  writePng(at("normal.png"), encodeNormalPng(result.normal));
  writeExr(at("reflectance.exr"), result.reflectanceCoarse);
  writePng(at("reflectance.png"), linearToSrgb8(result.reflectanceCoarse));
  writeExr(at("reflectance_refined.exr"), result.reflectanceRefined);
  writePng(at("reflectance_refined.png"), linearToSrgb8(result.reflectanceRefined));
  writeExr(at("shading_initial.exr"), result.shadingInitial);
  writeExr(at("shading.exr"), result.shadingRefined);
  writePng(at("shading.png"), hdrPreview(result.shadingRefined));

  std::vector<Tile> tiles = {
      {"top (input)", linearToSrgb8(result.topLinear)},
      {"depth", depth::depthPreview(depth)},
      {"depth confidence", confidencePreview(result.depth.confidence)},
      {"normal (" + result.normalSource + ")", encodeNormalPng(result.normal)},
      {"reflectance (coarse)", linearToSrgb8(result.reflectanceCoarse)},
      {"reflectance (refined)", linearToSrgb8(result.reflectanceRefined)},
      {"shading (refined)", hdrPreview(result.shadingRefined)},
  };
  nlohmann::json probes = nlohmann::json::array();
  for (size_t i = 0; i < result.probes.size(); ++i) {
    const ProbeResult& probe = result.probes[i];
    const std::string index = std::to_string(i);
    writeExr(at("light_" + index + ".exr"), probe.map);
    const cv::Mat mapPreview = hdrPreview(probe.map);
    writePng(at("light_" + index + ".png"), mapPreview);
    const cv::Mat composite = linearToSrgb8(probe.composite);
    writePng(at("insert_" + index + ".png"), composite);
    char where[96];
    std::snprintf(where, sizeof where, "(%.2f, %.2f, %.2f) m", probe.point.x(), probe.point.y(),
                  probe.point.z());
    tiles.push_back({"light at " + std::string(where), mapPreview});
    tiles.push_back({"spheres at " + std::string(where), composite});
    probes.push_back({{"index", i},
                      {"point", {probe.point.x(), probe.point.y(), probe.point.z()}},
                      {"sphere_radius", probe.radius},
                      {"map", "light_" + index + ".exr"},
                      {"insert", "insert_" + index + ".png"}});
  }
  writePng(at("preview.png"), contactSheet(tiles));

  manifest["probes"] = probes;
  manifest["seconds"] = stageTimes(result);
  manifest["quality"] = qualityIndicators(result);
  nlohmann::json files = nlohmann::json::object();
  for (const auto& entry : fs::directory_iterator(dir)) {
    files[entry.path().filename().string()] = sha256OfFile(entry.path().string());
  }
  manifest["files"] = files;
  writeAtomically(at("manifest.json"), [&](const std::string& temp) {
    std::ofstream out(temp);
    out << manifest.dump(2) << "\n";
    out.flush();
    if (!out) throw Error(at("manifest.json") + ": write failed");
  });
}

}  // namespace

void checkResultDirectory(const std::string& dirPath, bool overwrite) {
  const fs::path dir = fs::path(dirPath).lexically_normal();
  std::error_code ec;
  if (fs::exists(dir, ec) && !overwrite) {
    throw Error(dir.string() + ": already exists (choose another --out or pass --overwrite)");
  }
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
  const fs::path partial = dir.string() + ".partial";
  std::error_code ec;
  if (fs::exists(dir, ec) && !options.overwrite) {
    throw Error(dir.string() + ": already exists (choose another --out or pass --overwrite)");
  }
  fs::remove_all(partial, ec);
  if (!fs::create_directories(partial, ec) || ec) {
    throw Error(partial.string() + ": cannot create (" + ec.message() + ")");
  }
  nlohmann::json manifest = options.manifest;
  try {
    writeAll(result, partial, manifest);
    const fs::path old = dir.string() + ".old";
    if (fs::exists(dir)) {
      fs::remove_all(old);
      fs::rename(dir, old);
    }
    fs::rename(partial, dir);
    fs::remove_all(old, ec);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(partial, ec);
    throw Error(dir.string() + ": cannot write results (" + e.code().message() + ")");
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
  }
  return manifest;
}

}  // namespace rig::process
