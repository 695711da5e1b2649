// Tests of the speckle removal on the wrapping equirect layout.
#include "pipeline/depth/speckles.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace rig::depth {
namespace {

// A 20x16 patch (320 px) of disparity 10 on a background of 3, placed with its left edge at
// column `left` (wrapping); returns how many of its pixels survive a 200-pixel filter.
int survivingPatch(int left, int width = 16, int height = 20) {
  cv::Mat disparity(64, 128, CV_32F, cv::Scalar(3.f));
  for (int v = 20; v < 20 + height; ++v) {
    for (int k = 0; k < width; ++k) disparity.at<float>(v, (left + k) % disparity.cols) = 10.f;
  }
  removeSpeckles(disparity, 200);
  int kept = 0;
  for (int v = 20; v < 20 + height; ++v) {
    for (int k = 0; k < width; ++k) kept += disparity.at<float>(v, (left + k) % 128) == 10.f;
  }
  return kept;
}

TEST(Speckles, ARegionAboveTheLimitSurvivesWhereverItIs) {
  EXPECT_EQ(survivingPatch(50), 320);
  // Across the seam: columns 120-127 and 0-7 are one region of 320 pixels.
  EXPECT_EQ(survivingPatch(120), 320);
}

TEST(Speckles, ARegionBelowTheLimitGoesWhereverItIs) {
  EXPECT_EQ(survivingPatch(50, 8, 10), 0);
  EXPECT_EQ(survivingPatch(124, 8, 10), 0);  // 80 pixels, half on each side of the seam
}

TEST(Speckles, TheBackgroundStays) {
  cv::Mat disparity(64, 128, CV_32F, cv::Scalar(3.f));
  removeSpeckles(disparity, 200);
  EXPECT_EQ(cv::countNonZero(disparity == 3.f), 64 * 128);
}

}  // namespace
}  // namespace rig::depth
