// Tests of the colourised depth preview: layout, holes shown black, colours follow depth.
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "pipeline/depth/depth_preview.h"

namespace rig::depth {
namespace {

TEST(DepthPreview, ShowsTheMapAboveABarWithHolesBlack) {
  cv::Mat depth(64, 128, CV_32F);
  for (int u = 0; u < 128; ++u) depth.col(u).setTo(1.f + u / 32.f);
  depth.at<float>(10, 10) = 0.f;
  const cv::Mat preview = depthPreview(depth);
  ASSERT_EQ(preview.type(), CV_8UC3);
  EXPECT_EQ(preview.cols, 128);
  EXPECT_GT(preview.rows, 64);
  EXPECT_EQ(preview.at<cv::Vec3b>(10, 10), cv::Vec3b(0, 0, 0));
  // Near and far ends of the map get clearly different colours.
  const cv::Vec3i near = preview.at<cv::Vec3b>(30, 5), far = preview.at<cv::Vec3b>(30, 122);
  EXPECT_GT(cv::norm(near - far), 100.0);
}

TEST(DepthPreview, CopesWithAnEmptyOrConstantMap) {
  EXPECT_NO_THROW(depthPreview(cv::Mat::zeros(16, 32, CV_32F)));
  EXPECT_NO_THROW(depthPreview(cv::Mat(16, 32, CV_32F, cv::Scalar(2.f))));
}

}  // namespace
}  // namespace rig::depth
