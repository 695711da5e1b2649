// Image detail transferred into enlarged reflectance (see image_detail.h).
#include "pipeline/rnnet/image_detail.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"

namespace rig::rnnet {

cv::Mat transferImageDetail(const cv::Mat& reflectance, const cv::Mat& image, cv::Size runSize,
                            double exponent) {
  if (reflectance.type() != CV_32FC3 || reflectance.size() != image.size() ||
      image.channels() != 3) {
    throw Error("image detail: reflectance (CV_32FC3) and image (3 channels) must have one size");
  }
  if (!(exponent >= 0.0) || !std::isfinite(exponent)) {
    throw Error("image detail: the exponent must be a finite number >= 0");
  }
  if (exponent == 0.0 || runSize == image.size()) return reflectance.clone();
  // Below this (linear) the ratio is noise; it also keeps black pixels from dividing by zero.
  constexpr float kFloor = 1e-3f;
  constexpr float kMaxRatio = 5.f;
  const cv::Mat linear = srgbToLinear(image);
  cv::Mat small, smooth;
  cv::resize(linear, small, runSize, 0, 0, cv::INTER_AREA);
  cv::resize(small, smooth, image.size(), 0, 0, cv::INTER_LINEAR);
  cv::Mat out(reflectance.size(), CV_32FC3);
  const float a = static_cast<float>(exponent);
  for (int v = 0; v < out.rows; ++v) {
    const auto* r = reflectance.ptr<cv::Vec3f>(v);
    const auto* i = linear.ptr<cv::Vec3f>(v);
    const auto* s = smooth.ptr<cv::Vec3f>(v);
    auto* o = out.ptr<cv::Vec3f>(v);
    for (int u = 0; u < out.cols; ++u) {
      for (int c = 0; c < 3; ++c) {
        const float ratio =
            std::clamp((i[u][c] + kFloor) / (s[u][c] + kFloor), 1.f / kMaxRatio, kMaxRatio);
        o[u][c] = std::clamp(r[u][c] * std::pow(ratio, a), 0.f, 1.f);
      }
    }
  }
  return out;
}

}  // namespace rig::rnnet
