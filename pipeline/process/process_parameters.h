// The settings a processCapture run used, as recorded in a result's manifest.json.
#pragma once

#include <nlohmann/json.hpp>

#include "pipeline/process/process.h"

namespace rig::process {

// {"matcher", "threads", "sphere_radius_m", "map_height", "manhattan", "coarse",
//  "shading": {"occlusion_sheet_lights", "occlusion_sheet_depth_ratio"},
//  "net": {"base", "height", "mirror", "detail"}, "floor_reflection": {...},
//  "gloss_correction" (whether it ran), "gloss_correction_mode" (auto, on or off),
//  "gloss_weights", "plane_flattening": {"on", "sigma_px_at_512", "edge_log",
//  "min_region_share", "axis_cosine", "min_plane_share", "feather"}, "refine": {...}} for a run on
//  an image imageRows high; depthGiven: the run had a known depth instead of the matcher's. Why one
//  function: `rig process` and rigd both write result folders, and a user comparing two of them
//  must see every setting that changes the numbers in both.
nlohmann::json processParameters(const ProcessOptions& options, int imageRows, bool depthGiven);

// The gloss correction's mode as the manifest and --gloss-correction spell it: "auto", "on", "off".
const char* glossModeName(ProcessOptions::GlossMode mode);

}  // namespace rig::process
