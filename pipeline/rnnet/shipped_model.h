// Where the shipped RN-Net model files are found at run time, for every program that loads one.
#pragma once

#include <string>

namespace rig::rnnet {

// The shipped model files (models/ in the source tree; names set in cmake/ShippedModels.cmake).
inline constexpr const char* kShippedInt8Model = RIG_SHIPPED_INT8_MODEL;
inline constexpr const char* kShippedFloatModel = RIG_SHIPPED_FLOAT_MODEL;

// Finds a shipped model file by name: first beside the running executable's install prefix
// (<exe dir>/../share/rig/models, where the package installs them), then in the source tree the
// binary was built from (RIG_MODELS_DIR). Returns the first regular file found. Otherwise throws
// rig::Error "<context>: shipped model <name> not found (tried <places>)", followed by
// "; <advice>" when advice is given.
std::string findShippedModel(const std::string& name, const std::string& context,
                             const std::string& advice = "");

}  // namespace rig::rnnet
