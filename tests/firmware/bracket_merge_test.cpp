// Tests of the exposure-bracket merge (pair_capture.h mergeBracket) on synthetic brackets.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "firmware/rigd/pair_capture.h"
#include "pipeline/core/color.h"
#include "pipeline/core/error.h"

namespace rig::daemon {
namespace {

// A scene in linear light: a smooth gradient from 0.002 to 2 (a window far brighter than the
// room, beyond what one 8-bit exposure holds), photographed at `seconds` with a gain putting
// 1/64 s at the scene's own values; sRGB-encoded and clipped like a sensor.
cv::Mat photograph(const cv::Mat& radiance, double seconds) {
  cv::Mat exposed = radiance * (seconds * 64.0);
  return linearToSrgb8(exposed);
}

cv::Mat gradientScene() {
  cv::Mat radiance(32, 256, CV_32FC3);
  for (int y = 0; y < radiance.rows; ++y) {
    for (int x = 0; x < radiance.cols; ++x) {
      const float v = 0.002f * std::pow(1000.f, x / 255.f);
      radiance.at<cv::Vec3f>(y, x) = cv::Vec3f(v, 0.8f * v, 0.6f * v);
    }
  }
  return radiance;
}

TEST(BracketMerge, RecoversRadianceRatiosBeyondOneExposure) {
  const cv::Mat scene = gradientScene();
  const std::vector<int> times100us = {39, 156, 625};  // 1/256, 1/64, 1/16 s
  std::vector<cv::Mat> frames;
  for (int t : times100us) frames.push_back(photograph(scene, t * 1e-4));
  const cv::Mat hdr = mergeBracket(frames, times100us);
  ASSERT_EQ(hdr.type(), CV_32FC3);
  // Columns 40 and 215 are 1000^(175/255) = 114x apart in the scene; the middle exposure alone
  // clips the bright one. The merge must keep their ratio (Debevec's response is estimated, so
  // within a factor of 1.5).
  const double dark = hdr.at<cv::Vec3f>(16, 40)[1], bright = hdr.at<cv::Vec3f>(16, 215)[1];
  ASSERT_GT(dark, 0.0);
  const double ratio = bright / dark, truth = std::pow(1000.0, 175.0 / 255.0);
  EXPECT_GT(ratio, truth / 1.5) << "merged ratio " << ratio << ", scene " << truth;
  EXPECT_LT(ratio, truth * 1.5) << "merged ratio " << ratio << ", scene " << truth;
  EXPECT_TRUE(cv::checkRange(hdr));
}

// A camera that ignores the exposure control sends the same picture at every "exposure": no
// radiance can be recovered, and the merge must say so instead of returning a black image.
TEST(BracketMerge, RefusesExposuresThatDoNotDiffer) {
  const cv::Mat frame = photograph(gradientScene(), 156e-4);
  const std::vector<cv::Mat> frames = {frame, frame.clone(), frame.clone()};
  try {
    mergeBracket(frames, {39, 156, 625});
    FAIL() << "identical exposures were merged";
  } catch (const rig::Error& error) {
    EXPECT_NE(std::string(error.what()).find("do not differ"), std::string::npos) << error.what();
  }
}

TEST(BracketMerge, RefusesMismatchedInput) {
  const cv::Mat frame = photograph(gradientScene(), 156e-4);
  EXPECT_THROW(mergeBracket({frame}, {156}), rig::Error);
  EXPECT_THROW(mergeBracket({frame, frame}, {156}), rig::Error);
  cv::Mat small;
  cv::resize(frame, small, cv::Size(128, 16));
  EXPECT_THROW(mergeBracket({frame, small}, {39, 156}), rig::Error);
}

}  // namespace
}  // namespace rig::daemon
