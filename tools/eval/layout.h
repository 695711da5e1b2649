// Finding the prediction / ground-truth file pairs `rig eval` scores, in the known folder layouts.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rig::eval {

// Where to look. Directories are searched in the layouts below; a non-empty explicit file
// replaces discovery of that quantity (on its side: prediction or ground truth).
//
// Ground truth: rig synth (depth.exr, normal.exr, reflectance.png or reflectance.exr,
// probe_<i>.exr) or lrg360 (depth_gt.exr, normal_gt.png, albedo_gt.png).
// Prediction: ours (depth.exr, normal.exr or normal.png, reflectance.png = coarse,
// reflectance_refined.png, light_<i>.exr scored against probe_<i>.exr) or the paper's
// (output_normal.png, output_albedo_coarse.png, output_albedo_refined.png; no depth).
struct EvalSources {
  std::string gtDir;
  std::string predDir;
  std::string depth, normal, reflectance, light;          // explicit prediction files
  std::string depthGt, normalGt, reflectanceGt, lightGt;  // explicit ground-truth files
};

struct FilePair {
  std::string pred;
  std::string gt;
};

struct NamedPair {
  std::string name;  // reflectance: "refined", "coarse" or "given"; lighting: "light_0", ...
  FilePair files;
};

struct EvalFiles {
  std::optional<FilePair> depth;
  std::optional<FilePair> normal;
  std::vector<NamedPair> reflectance;
  std::vector<NamedPair> lights;
  // The ground truth's normals when found, with or without a predicted normal map: they split
  // each reflectance error by surface (floor, ceiling, wall). Empty when there are none.
  std::string normalGt;
  // One line per quantity that could not be paired, saying which side is missing and where
  // it was looked for.
  std::vector<std::string> missing;
};

// Throws rig::Error when a named directory or explicit file does not exist, when --light and
// --light-gt are not given together, or when no pair at all is found.
EvalFiles discoverFiles(const EvalSources& sources);

}  // namespace rig::eval
