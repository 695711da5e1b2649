// The settings a processCapture run used, as recorded in a result's manifest.json.
#pragma once

#include <nlohmann/json.hpp>

#include "pipeline/process/process.h"

namespace rig::process {

// {"matcher", "threads", "sphere_radius_m", "map_height", "manhattan", "coarse",
//  "net": {"base", "height", "mirror", "detail"}, "floor_reflection": {...},
//  "gloss_correction", "gloss_weights", "refine": {...}} for a run on an image
// imageRows high. Why one function: `rig process` and rigd both write result folders, and a
// user comparing two of them must see every setting that changes the numbers in both.
nlohmann::json processParameters(const ProcessOptions& options, int imageRows);

}  // namespace rig::process
