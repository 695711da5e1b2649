// Loading the capture that `rig light` and `rig insert` build a near-field light from.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace rig::cli {

struct LightInputs {
  cv::Mat linearTop;  // CV_32FC3 linear RGB
  cv::Mat depth;      // CV_32F radial metres
};

// topPath: a linear EXR (used as is, e.g. rig synth's top.exr) or an 8-bit sRGB PNG (decoded to
// linear); depthPath: a one-channel EXR. Throws rig::Error naming the file at fault, including
// for mismatched sizes or a non-2:1 image.
LightInputs loadLightInputs(const std::string& topPath, const std::string& depthPath);

// Same path with its extension replaced, e.g. map.exr -> map.png for the preview.
std::string withExtension(const std::string& path, const std::string& extension);

// An exposure that maps the 99th percentile of the luminance of a linear image to at most 1, so
// HDR previews are not clipped white; 1 for images already in [0, 1].
float previewExposure(const cv::Mat& linear);

}  // namespace rig::cli
