// Tests of the sRGB transfer functions.
#include "pipeline/core/color.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace rig {
namespace {

TEST(Color, SrgbRoundTrip) {
  for (int i = 0; i <= 1000; ++i) {
    const float x = i / 1000.f;
    EXPECT_NEAR(linearToSrgb(srgbToLinear(x)), x, 1e-6f);
  }
}

TEST(Color, KnownValues) {
  EXPECT_NEAR(srgbToLinear(0.5f), 0.21404f, 1e-5f);
  EXPECT_NEAR(linearToSrgb(0.18f), 0.46135f, 1e-5f);
  EXPECT_EQ(srgbToLinear(0.f), 0.f);
  EXPECT_NEAR(srgbToLinear(1.f), 1.f, 1e-7f);
}

TEST(Color, EightBitImagesRoundTrip) {
  cv::Mat image(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) image.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
  const cv::Mat back = linearToSrgb8(srgbToLinear(image));
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
  // Exposure scales before encoding; NaN and negative clip to 0.
  cv::Mat odd(1, 3, CV_32F);
  odd.at<float>(0) = std::nanf("");
  odd.at<float>(1) = -1.f;
  odd.at<float>(2) = 0.5f;
  const cv::Mat enc = linearToSrgb8(odd, 2.f);
  EXPECT_EQ(enc.at<uint8_t>(0), 0);
  EXPECT_EQ(enc.at<uint8_t>(1), 0);
  EXPECT_EQ(enc.at<uint8_t>(2), 255);
}

// A float image linearises every value, whatever its channel count: the 3-channel float path
// once converted only the first third of each row (forEach<float> walks pixels, not values).
TEST(Color, FloatImagesLineariseEveryChannelOfEveryColumn) {
  for (int channels : {1, 3}) {
    cv::Mat eight(4, 60, CV_8UC(channels));
    cv::randu(eight, 0, 256);
    cv::Mat encoded;
    eight.convertTo(encoded, CV_32FC(channels), 1.0 / 255.0);
    const cv::Mat fromFloat = srgbToLinear(encoded);
    const cv::Mat fromTable = srgbToLinear(eight);
    ASSERT_EQ(fromFloat.type(), CV_32FC(channels));
    EXPECT_LT(cv::norm(fromFloat, fromTable, cv::NORM_INF), 1e-6) << channels << " channels";
  }
}

// The table encoder must give exactly the direct formula: every 64th float bit pattern in
// [0, 1.5] (about 17 M values, so every level boundary is crossed many times), and the
// neighbours of each boundary.
TEST(Color, TableEncodingEqualsDirectEncoding) {
  std::vector<float> values;
  uint32_t top;
  const float limit = 1.5f;
  std::memcpy(&top, &limit, sizeof top);
  for (uint32_t bits = 0; bits <= top; bits += 64) {
    float f;
    std::memcpy(&f, &bits, sizeof f);
    values.push_back(f);
  }
  for (int level = 0; level < 256; ++level) {
    const float boundary = srgbToLinear((level + 0.5f) / 255.f);
    float f = boundary;
    for (int step = 0; step < 8; ++step) f = std::nextafter(f, 0.f);
    for (int step = 0; step < 16; ++step, f = std::nextafter(f, 2.f)) values.push_back(f);
  }
  values.push_back(-0.f);
  values.push_back(std::numeric_limits<float>::infinity());
  values.push_back(-std::numeric_limits<float>::infinity());
  cv::Mat linear(1, static_cast<int>(values.size()), CV_32F, values.data());
  const cv::Mat encoded = linearToSrgb8(linear);
  int mismatches = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    if (encoded.at<uint8_t>(0, static_cast<int>(i)) != linearToSrgb8Direct(values[i])) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace rig
