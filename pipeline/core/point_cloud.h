// Depth map <-> point cloud in the top camera frame (X = depth * d(u, v)).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace rig {

struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> colors;  // linear RGB, same length as points or empty
  std::vector<Eigen::Vector2i> pixels;  // (u, v) each point came from, or empty
};

// Every pixel with depth > 0 (finite) becomes a point; `color` (CV_32FC3 RGB, optional) is
// copied beside it.
PointCloud pointCloudFromDepth(const cv::Mat& depth, const cv::Mat& color = cv::Mat());

// Per-pixel points as an image, CV_32FC3; invalid pixels are (0, 0, 0).
cv::Mat pointMapFromDepth(const cv::Mat& depth);

// Projects points into a W x H equirect depth map keeping the nearest per pixel (0 = empty).
cv::Mat depthFromPointCloud(const std::vector<Eigen::Vector3f>& points, int width, int height);

}  // namespace rig
