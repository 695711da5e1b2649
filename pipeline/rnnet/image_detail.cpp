// Image detail transferred into enlarged reflectance (see image_detail.h).
#include "pipeline/rnnet/image_detail.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/rnnet/run_scaled.h"

namespace rig::rnnet {

cv::Mat transferImageDetail(const cv::Mat& reflectance, const cv::Mat& image, int runHeight,
                            double exponent) {
  if (reflectance.type() != CV_32FC3 || reflectance.size() != image.size() ||
      (image.type() != CV_8UC3 && image.type() != CV_32FC3)) {
    throw Error(
        "image detail: reflectance (CV_32FC3) and image (CV_8UC3 or CV_32FC3 sRGB) must have "
        "one size");
  }
  if (!(exponent >= 0.0) || !std::isfinite(exponent)) {
    throw Error("image detail: the exponent must be a finite number >= 0");
  }
  if (exponent == 0.0 || effectiveRunHeight(runHeight, image.rows) == 0) return reflectance.clone();
  const cv::Size runSize(2 * runHeight, runHeight);
  // Below this (linear) the ratio is noise; it also keeps black pixels from dividing by zero.
  constexpr float kFloor = 1e-3f;
  constexpr float kMaxRatio = 5.f;
  const cv::Mat linear = srgbToLinear(image);
  cv::Mat small, smooth;
  cv::resize(linear, small, runSize, 0, 0, cv::INTER_AREA);
  cv::resize(small, smooth, image.size(), 0, 0, cv::INTER_LINEAR);
  cv::Mat out(reflectance.size(), CV_32FC3);
  const float a = static_cast<float>(exponent);
  const int values = out.cols * 3;
  for (int v = 0; v < out.rows; ++v) {
    const float* r = reflectance.ptr<float>(v);
    const float* i = linear.ptr<float>(v);
    const float* s = smooth.ptr<float>(v);
    float* o = out.ptr<float>(v);
    for (int k = 0; k < values; ++k) {
      o[k] = std::clamp((i[k] + kFloor) / (s[k] + kFloor), 1.f / kMaxRatio, kMaxRatio);
    }
    // pow only when needed: at the default a = 1 it would be most of the stage's time.
    if (a != 1.f) {
      for (int k = 0; k < values; ++k) o[k] = std::pow(o[k], a);
    }
    for (int k = 0; k < values; ++k) o[k] = std::clamp(r[k] * o[k], 0.f, 1.f);
  }
  return out;
}

}  // namespace rig::rnnet
