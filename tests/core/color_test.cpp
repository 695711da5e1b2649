// Tests of the sRGB transfer functions.
#include "pipeline/core/color.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rig
