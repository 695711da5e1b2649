// sRGB <-> linear conversions (IEC 61966-2-1 transfer function).
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace rig {

float srgbToLinear(float encoded);
float linearToSrgb(float linear);

// 8-bit sRGB (CV_8UC1/3) or float sRGB in [0, 1] -> linear float of the same channel count.
cv::Mat srgbToLinear(const cv::Mat& encoded);
// One linear value -> 8-bit sRGB: clipped to [0, 1] (NaN -> 0), encoded, rounded. The
// reference for linearToSrgb8, which gives the same result from a table.
uint8_t linearToSrgb8Direct(float linear);
// Linear float -> 8-bit sRGB, clipping to [0, 1] after multiplying by `exposure`.
cv::Mat linearToSrgb8(const cv::Mat& linear, float exposure = 1.f);

}  // namespace rig
