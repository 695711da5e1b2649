// Shared by `rig rnnet` and `rig rnnet-quantize`: loading a top image + depth as the net's input.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace rig::cli {

struct RnnetInputs {
  cv::Mat srgb;   // CV_32FC3, sRGB-encoded RGB in [0, 1] (what the shipped nets take)
  cv::Mat depth;  // CV_32F radial metres
};

// top: 8-bit sRGB PNG (or linear EXR, sRGB-encoded here); depth: one-channel EXR of the same
// size. Throws rig::Error naming the file at fault (missing, unreadable, size mismatch).
RnnetInputs loadRnnetInputs(const std::string& topPath, const std::string& depthPath);

}  // namespace rig::cli
