// Loading and checking the top image and depth map behind the lighting commands.
#include "tools/rig/light_inputs.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/envlight/near_field_light.h"

namespace rig::cli {

LightInputs loadLightInputs(const std::string& topPath, const std::string& depthPath) {
  requireReadableFile(topPath);
  requireReadableFile(depthPath);
  LightInputs in{readLinearRgb(topPath), readExr(depthPath)};
  if (in.depth.channels() != 1) throw Error(depthPath + ": depth must have one channel (Y)");
  requireEquirect(in.linearTop, topPath.c_str());
  requireEquirect(in.depth, depthPath.c_str());
  if (in.linearTop.size() != in.depth.size()) {
    throw Error(topPath + " is " + std::to_string(in.linearTop.cols) + "x" +
                std::to_string(in.linearTop.rows) + " but " + depthPath + " is " +
                std::to_string(in.depth.cols) + "x" + std::to_string(in.depth.rows));
  }
  envlight::requireLightInputs(in.linearTop, in.depth);
  return in;
}

std::string withExtension(const std::string& path, const std::string& extension) {
  return std::filesystem::path(path).replace_extension(extension).string();
}

float previewExposure(const cv::Mat& linear) {
  std::vector<float> luminance;
  luminance.reserve(linear.total());
  for (auto it = linear.begin<cv::Vec3f>(); it != linear.end<cv::Vec3f>(); ++it) {
    luminance.push_back(0.2126f * (*it)[0] + 0.7152f * (*it)[1] + 0.0722f * (*it)[2]);
  }
  if (luminance.empty()) return 1.f;
  const size_t k = luminance.size() * 99 / 100;
  std::nth_element(luminance.begin(), luminance.begin() + k, luminance.end());
  const float p99 = luminance[k];
  return p99 > 1.f ? 1.f / p99 : 1.f;
}

}  // namespace rig::cli
