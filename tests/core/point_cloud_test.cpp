// Tests of depth map <-> point cloud conversion.
#include "pipeline/core/point_cloud.h"

#include <gtest/gtest.h>

#include "pipeline/core/equirect.h"

namespace rig {
namespace {

TEST(PointCloud, DepthToPointsAndBack) {
  cv::Mat depth(64, 128, CV_32F);
  cv::randu(depth, 0.5, 8.0);
  depth.at<float>(10, 10) = 0.f;
  depth.at<float>(11, 10) = std::nanf("");
  const PointCloud cloud = pointCloudFromDepth(depth);
  EXPECT_EQ(cloud.points.size(), 64u * 128u - 2u);
  const Equirect grid = Equirect::of(depth);
  for (size_t i = 0; i < cloud.points.size(); i += 97) {
    const Eigen::Vector2i px = cloud.pixels[i];
    EXPECT_NEAR(cloud.points[i].norm(), depth.at<float>(px.y(), px.x()), 1e-5);
    const Eigen::Vector2d back = grid.pixel(cloud.points[i].cast<double>());
    EXPECT_NEAR(back.x(), px.x(), 1e-3);
    EXPECT_NEAR(back.y(), px.y(), 1e-3);
  }
  const cv::Mat again = depthFromPointCloud(cloud.points, 128, 64);
  EXPECT_EQ(again.at<float>(10, 10), 0.f);
  for (int v = 0; v < 64; ++v) {
    for (int u = 0; u < 128; ++u) {
      const float d = depth.at<float>(v, u);
      if (d > 0) {
        ASSERT_NEAR(again.at<float>(v, u), d, 1e-5 * d);
      }
    }
  }
}

TEST(PointCloud, ProjectionKeepsNearest) {
  const std::vector<Eigen::Vector3f> points = {{0, 0, 5}, {0, 0, 2}, {0, 0, 3}};
  const cv::Mat depth = depthFromPointCloud(points, 64, 32);
  double maxValue;
  cv::minMaxLoc(depth, nullptr, &maxValue);
  EXPECT_FLOAT_EQ(static_cast<float>(maxValue), 2.f);
  EXPECT_EQ(cv::countNonZero(depth), 1);
}

TEST(PointCloud, PointMapMatchesCloud) {
  cv::Mat depth(8, 16, CV_32F, cv::Scalar(2.f));
  const cv::Mat map = pointMapFromDepth(depth);
  const cv::Vec3f p = map.at<cv::Vec3f>(3, 5);
  EXPECT_NEAR(std::sqrt(p.dot(p)), 2.f, 1e-6);
}

}  // namespace
}  // namespace rig
