// Finding the prediction / ground-truth file pairs `rig eval` scores, in the known folder layouts.
#include "tools/eval/layout.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include <nlohmann/json.hpp>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"

namespace rig::eval {

namespace {

namespace fs = std::filesystem;

void requireDirectory(const std::string& dir, const char* option) {
  if (dir.empty()) return;
  std::error_code error;
  if (!fs::is_directory(dir, error)) {
    throw Error(dir + ": not a directory (given as " + option + ")");
  }
}

std::string joined(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

struct Search {
  std::string found;               // empty when nothing matched
  std::vector<std::string> tried;  // paths looked at, for the "missing" line

  std::string described() const {
    if (tried.empty()) return "no folder given";
    std::string text = "looked for " + tried.front();
    for (size_t i = 1; i < tried.size(); ++i) text += ", " + tried[i];
    return text;
  }
};

// The explicit file if given (it must exist), else the first candidate present in `dir`.
Search find(const std::string& explicitFile, const std::string& dir,
            const std::vector<std::string>& candidates) {
  if (!explicitFile.empty()) {
    requireReadableFile(explicitFile);
    return {explicitFile, {explicitFile}};
  }
  Search search;
  if (dir.empty()) return search;
  for (const std::string& name : candidates) {
    const std::string path = joined(dir, name);
    search.tried.push_back(path);
    std::error_code error;
    if (search.found.empty() && fs::is_regular_file(path, error)) search.found = path;
  }
  return search;
}

// Pairs one quantity, or records why it could not be paired.
std::optional<FilePair> pair(const std::string& quantity, const Search& pred, const Search& gt,
                             std::vector<std::string>& missing) {
  if (!pred.found.empty() && !gt.found.empty()) return FilePair{pred.found, gt.found};
  if (pred.found.empty() && gt.found.empty()) {
    missing.push_back(quantity + ": neither prediction nor ground truth found");
  } else if (pred.found.empty()) {
    missing.push_back(quantity + ": no prediction (" + pred.described() + ")");
  } else {
    missing.push_back(quantity + ": no ground truth (" + gt.described() + ")");
  }
  return std::nullopt;
}

// Files named <prefix><index>.exr in `dir`, by index.
std::map<long, std::string> indexedExrFiles(const std::string& dir, const std::string& prefix) {
  std::map<long, std::string> files;
  if (dir.empty()) return files;
  const std::regex pattern(prefix + "([0-9]{1,9})\\.exr");
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::smatch match;
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && std::regex_match(name, match, pattern)) {
      files[std::stol(match[1].str())] = entry.path().string();
    }
  }
  return files;
}

void discoverReflectance(const EvalSources& sources, const Search& gt, EvalFiles& files) {
  if (!sources.reflectance.empty()) {
    if (auto found = pair("reflectance", find(sources.reflectance, "", {}), gt, files.missing)) {
      files.reflectance.push_back({"given", *found});
    }
    return;
  }
  // Ours first, then the paper's names; one file per variant.
  const Search refined =
      find("", sources.predDir, {"reflectance_refined.png", "output_albedo_refined.png"});
  const Search coarse = find("", sources.predDir, {"reflectance.png", "output_albedo_coarse.png"});
  if (refined.found.empty() && coarse.found.empty()) {
    Search none = refined;
    none.tried.insert(none.tried.end(), coarse.tried.begin(), coarse.tried.end());
    pair("reflectance", none, gt, files.missing);
    return;
  }
  for (const auto& [name, search] : {std::pair{"refined", refined}, std::pair{"coarse", coarse}}) {
    if (search.found.empty()) continue;
    if (auto found = pair(std::string("reflectance ") + name, search, gt, files.missing)) {
      files.reflectance.push_back({name, *found});
    }
  }
}

// Where each map was taken, by file name, from the folder's own record: a `rig process` result's
// manifest.json (probes[].map, probes[].point) or a `rig synth` room's scene.json
// (probes[].file, probes[].position). Empty when the folder records none (then maps pair by
// index alone); a record that cannot be read counts as none.
std::map<std::string, std::array<double, 3>> recordedPoints(const std::string& dir,
                                                            const std::string& recordName,
                                                            const char* fileKey,
                                                            const char* pointKey) {
  std::map<std::string, std::array<double, 3>> points;
  if (dir.empty()) return points;
  std::ifstream in(joined(dir, recordName));
  if (!in) return points;
  const nlohmann::json record = nlohmann::json::parse(in, nullptr, false);
  if (!record.is_object() || !record.contains("probes") || !record["probes"].is_array()) {
    return points;
  }
  for (const auto& probe : record["probes"]) {
    if (!probe.is_object() || !probe.contains(fileKey) || !probe.contains(pointKey)) continue;
    const auto& point = probe[pointKey];
    if (!probe[fileKey].is_string() || !point.is_array() || point.size() != 3) continue;
    std::array<double, 3> xyz{};
    bool numbers = true;
    for (int k = 0; k < 3; ++k) {
      numbers = numbers && point[k].is_number();
      if (numbers) xyz[k] = point[k].get<double>();
    }
    if (numbers) points[probe[fileKey].get<std::string>()] = xyz;
  }
  return points;
}

std::string pointText(const std::array<double, 3>& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", p[0], p[1], p[2]);
  return text;
}

void discoverLights(const EvalSources& sources, EvalFiles& files) {
  if (sources.light.empty() != sources.lightGt.empty()) {
    throw Error("--light and --light-gt must be given together (prediction and ground truth)");
  }
  if (!sources.light.empty()) {
    requireReadableFile(sources.light);
    requireReadableFile(sources.lightGt);
    files.lights.push_back({"light", {sources.light, sources.lightGt}});
    return;
  }
  const auto lights = indexedExrFiles(sources.predDir, "light_");
  const auto probes = indexedExrFiles(sources.gtDir, "probe_");
  // The partner of an indexed file, described as discovery would have looked for it.
  auto partner = [](const std::string& dir, const std::string& name) {
    Search search;
    if (!dir.empty()) search.tried.push_back(joined(dir, name));
    return search.described();
  };
  // Maps are compared only where they were taken at the same point: light_i and probe_i need
  // not be (rig process chooses its points when none are given), and a map from elsewhere
  // would be scored as if it were wrong.
  const auto lightPoints = recordedPoints(sources.predDir, "manifest.json", "map", "point");
  const auto probePoints = recordedPoints(sources.gtDir, "scene.json", "file", "position");
  constexpr double kSamePointMetres = 0.01;
  for (const auto& [index, path] : lights) {
    const std::string name = "light_" + std::to_string(index);
    const auto probe = probes.find(index);
    if (probe == probes.end()) {
      files.missing.push_back(name + ": no ground truth (" +
                              partner(sources.gtDir, "probe_" + std::to_string(index) + ".exr") +
                              ")");
      continue;
    }
    const auto at = lightPoints.find(name + ".exr");
    const auto truthAt = probePoints.find("probe_" + std::to_string(index) + ".exr");
    if (at != lightPoints.end() && truthAt != probePoints.end()) {
      double squared = 0;
      for (int k = 0; k < 3; ++k) {
        squared += (at->second[k] - truthAt->second[k]) * (at->second[k] - truthAt->second[k]);
      }
      if (std::sqrt(squared) > kSamePointMetres) {
        files.missing.push_back(name + ": taken at " + pointText(at->second) + ", probe_" +
                                std::to_string(index) + " at " + pointText(truthAt->second) +
                                ": not the same point");
        continue;
      }
    }
    files.lights.push_back({name, {path, probe->second}});
  }
  for (const auto& [index, path] : probes) {
    if (!lights.count(index)) {
      files.missing.push_back("probe_" + std::to_string(index) + ": no prediction (" +
                              partner(sources.predDir, "light_" + std::to_string(index) + ".exr") +
                              ")");
    }
  }
}

}  // namespace

EvalFiles discoverFiles(const EvalSources& sources) {
  requireDirectory(sources.gtDir, "--gt");
  requireDirectory(sources.predDir, "--pred");
  EvalFiles files;
  files.depth =
      pair("depth", find(sources.depth, sources.predDir, {"depth.exr"}),
           find(sources.depthGt, sources.gtDir, {"depth.exr", "depth_gt.exr"}), files.missing);
  const Search normalGt = find(sources.normalGt, sources.gtDir, {"normal.exr", "normal_gt.png"});
  files.normalGt = normalGt.found;
  files.normal =
      pair("normal",
           find(sources.normal, sources.predDir, {"normal.exr", "normal.png", "output_normal.png"}),
           normalGt, files.missing);
  discoverReflectance(sources,
                      find(sources.reflectanceGt, sources.gtDir,
                           {"reflectance.png", "albedo_gt.png", "reflectance.exr"}),
                      files);
  discoverLights(sources, files);
  if (!files.depth && !files.normal && files.reflectance.empty() && files.lights.empty()) {
    std::string why;
    for (const std::string& line : files.missing) why += "; " + line;
    throw Error("nothing to evaluate" + why);
  }
  return files;
}

}  // namespace rig::eval
