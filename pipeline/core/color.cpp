// sRGB <-> linear conversions.
#include "pipeline/core/color.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace rig {

float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float c) {
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.f / 2.4f) - 0.055f;
}

cv::Mat srgbToLinear(const cv::Mat& encoded) {
  cv::Mat linear;
  if (encoded.depth() == CV_8U) {
    static const std::array<float, 256> table = [] {
      std::array<float, 256> t{};
      for (int i = 0; i < 256; ++i) t[i] = srgbToLinear(i / 255.f);
      return t;
    }();
    linear.create(encoded.size(), CV_MAKETYPE(CV_32F, encoded.channels()));
    const int n = static_cast<int>(encoded.total() * encoded.channels());
    cv::Mat flatIn = encoded.isContinuous() ? encoded : encoded.clone();
    const uint8_t* in = flatIn.ptr<uint8_t>();
    float* out = linear.ptr<float>();
    for (int i = 0; i < n; ++i) out[i] = table[in[i]];
    return linear;
  }
  encoded.convertTo(linear, CV_MAKETYPE(CV_32F, encoded.channels()));
  linear.forEach<float>([](float& c, const int*) { c = srgbToLinear(c); });
  return linear;
}

cv::Mat linearToSrgb8(const cv::Mat& linear, float exposure) {
  CV_Assert(linear.depth() == CV_32F);
  cv::Mat src = linear.isContinuous() ? linear : linear.clone();
  cv::Mat out(linear.size(), CV_MAKETYPE(CV_8U, linear.channels()));
  const float* in = src.ptr<float>();
  uint8_t* dst = out.ptr<uint8_t>();
  const size_t n = linear.total() * linear.channels();
  for (size_t i = 0; i < n; ++i) {
    float c = in[i] * exposure;
    c = std::isfinite(c) ? std::clamp(c, 0.f, 1.f) : 0.f;
    dst[i] = static_cast<uint8_t>(std::lround(linearToSrgb(c) * 255.f));
  }
  return out;
}

}  // namespace rig
