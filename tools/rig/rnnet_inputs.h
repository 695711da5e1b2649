// Shared by `rig rnnet` and `rig rnnet-quantize`: the shipped model's location and input loading.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace rig::cli {

// The shipped model files (models/ in the source tree; names from cmake/ShippedModels.cmake).
inline constexpr const char* kShippedInt8Model = RIG_SHIPPED_INT8_MODEL;
inline constexpr const char* kShippedFloatModel = RIG_SHIPPED_FLOAT_MODEL;

// Finds a shipped model file by name: beside the executable's install prefix
// (<exe dir>/../share/rig/models), then in the source tree the binary was built from
// (RIG_MODELS_DIR, a compile definition). Throws rig::Error listing the places tried.
std::string findShippedModel(const std::string& name);

struct RnnetInputs {
  cv::Mat srgb;   // CV_32FC3, sRGB-encoded RGB in [0, 1] (what the shipped nets take)
  cv::Mat depth;  // CV_32F radial metres
};

// top: 8-bit sRGB PNG (or linear EXR, sRGB-encoded here); depth: one-channel EXR of the same
// size. Throws rig::Error naming the file at fault (missing, unreadable, size mismatch).
RnnetInputs loadRnnetInputs(const std::string& topPath, const std::string& depthPath);

}  // namespace rig::cli
