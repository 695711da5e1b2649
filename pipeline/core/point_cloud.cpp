// Depth map <-> point cloud in the top camera frame.
#include "pipeline/core/point_cloud.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/equirect.h"

namespace rig {

PointCloud pointCloudFromDepth(const cv::Mat& depth, const cv::Mat& color) {
  CV_Assert(depth.type() == CV_32F);
  CV_Assert(color.empty() || (color.type() == CV_32FC3 && color.size() == depth.size()));
  const Equirect grid = Equirect::of(depth);
  PointCloud cloud;
  for (int v = 0; v < depth.rows; ++v) {
    const float* d = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (!(d[u] > 0.f) || !std::isfinite(d[u])) continue;
      cloud.points.push_back((grid.direction(u, v) * d[u]).cast<float>());
      cloud.pixels.emplace_back(u, v);
      if (!color.empty()) {
        const cv::Vec3f c = color.at<cv::Vec3f>(v, u);
        cloud.colors.emplace_back(c[0], c[1], c[2]);
      }
    }
  }
  return cloud;
}

cv::Mat pointMapFromDepth(const cv::Mat& depth) {
  CV_Assert(depth.type() == CV_32F);
  const Equirect grid = Equirect::of(depth);
  cv::Mat points(depth.size(), CV_32FC3, cv::Scalar::all(0));
  for (int v = 0; v < depth.rows; ++v) {
    const float* d = depth.ptr<float>(v);
    auto* out = points.ptr<cv::Vec3f>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (!(d[u] > 0.f) || !std::isfinite(d[u])) continue;
      const Eigen::Vector3d x = grid.direction(u, v) * d[u];
      out[u] = cv::Vec3f(static_cast<float>(x.x()), static_cast<float>(x.y()),
                         static_cast<float>(x.z()));
    }
  }
  return points;
}

cv::Mat depthFromPointCloud(const std::vector<Eigen::Vector3f>& points, int width, int height) {
  const Equirect grid(width, height);
  cv::Mat depth(height, width, CV_32F, cv::Scalar(0));
  for (const Eigen::Vector3f& p : points) {
    const double r = p.cast<double>().norm();
    if (!(r > 0.0)) continue;
    const Eigen::Vector2d px = grid.pixel(p.cast<double>());
    int u = static_cast<int>(std::lround(px.x()));
    const int v = std::clamp(static_cast<int>(std::lround(px.y())), 0, height - 1);
    u = (u % width + width) % width;
    float& slot = depth.at<float>(v, u);
    if (slot == 0.f || r < slot) slot = static_cast<float>(r);
  }
  return depth;
}

}  // namespace rig
