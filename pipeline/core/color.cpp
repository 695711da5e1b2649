// sRGB <-> linear conversions.
#include "pipeline/core/color.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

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
  // Every value, not every pixel: forEach<float> on a 3-channel image walks only a third of it.
  const size_t n = linear.total() * linear.channels();
  float* values = linear.ptr<float>();  // convertTo's output is continuous
  for (size_t i = 0; i < n; ++i) values[i] = srgbToLinear(values[i]);
  return linear;
}

uint8_t linearToSrgb8Direct(float linear) {
  const float c = std::isfinite(linear) ? std::clamp(linear, 0.f, 1.f) : 0.f;
  return static_cast<uint8_t>(std::lround(linearToSrgb(c) * 255.f));
}

namespace {

// Encodes linear values to 8-bit sRGB without a pow per value (pow was ~0.13 s of writing a
// 512x1024 result folder). thresholds[k] is the smallest float whose direct encoding is >= k,
// found by bisection over the float's bits (the direct encoding is monotonic), so the table
// gives exactly linearToSrgb8Direct. A bucket of 1/4096 spans at most one level boundary (the
// steepest slope, 12.92 * 255 levels per unit at 0, is 0.8 level per bucket), so one table
// lookup and at most two comparisons find the level.
class Srgb8Encoder {
 public:
  Srgb8Encoder() {
    thresholds_[0] = 0.f;
    for (int level = 1; level <= 255; ++level) {
      uint32_t low = 0, high = bitsOf(1.f);  // direct(low) < level <= direct(high)
      while (high - low > 1) {
        const uint32_t middle = low + (high - low) / 2;
        (linearToSrgb8Direct(floatOf(middle)) >= level ? high : low) = middle;
      }
      thresholds_[level] = floatOf(high);
    }
    thresholds_[256] = std::numeric_limits<float>::infinity();
    for (int bucket = 0; bucket < kBuckets; ++bucket) {
      const float start = static_cast<float>(bucket) / kBuckets;
      bucketLevel_[bucket] = linearToSrgb8Direct(start);
    }
  }

  uint8_t operator()(float linear) const {
    if (!(linear > 0.f)) return 0;                           // also NaN
    if (linear >= 1.f) return std::isinf(linear) ? 0 : 255;  // non-finite -> 0, as direct
    int level = bucketLevel_[static_cast<int>(linear * kBuckets)];
    while (linear >= thresholds_[level + 1]) ++level;
    return static_cast<uint8_t>(level);
  }

 private:
  static constexpr int kBuckets = 4096;
  static uint32_t bitsOf(float f) {
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
  }
  static float floatOf(uint32_t u) {
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
  }
  std::array<float, 257> thresholds_{};
  std::array<uint8_t, kBuckets> bucketLevel_{};
};

}  // namespace

cv::Mat linearToSrgb8(const cv::Mat& linear, float exposure) {
  CV_Assert(linear.depth() == CV_32F);
  static const Srgb8Encoder encode;
  cv::Mat src = linear.isContinuous() ? linear : linear.clone();
  cv::Mat out(linear.size(), CV_MAKETYPE(CV_8U, linear.channels()));
  const float* in = src.ptr<float>();
  uint8_t* dst = out.ptr<uint8_t>();
  const size_t n = linear.total() * linear.channels();
  for (size_t i = 0; i < n; ++i) dst[i] = encode(in[i] * exposure);
  return out;
}

}  // namespace rig
