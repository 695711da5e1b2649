// Angular disparity <-> depth for the rectified top/bottom rig.
#include "pipeline/core/stereo_geometry.h"

#include <cmath>

#include "pipeline/core/equirect.h"

namespace rig {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double depthFromDisparity(double thetaTop, double deltaTheta, double baseline) {
  if (!(deltaTheta > 0.0) || !(baseline > 0.0)) return 0.0;
  const double depth = baseline * (std::sin(thetaTop) / std::tan(deltaTheta) + std::cos(thetaTop));
  return std::isfinite(depth) && depth > 0.0 ? depth : 0.0;
}

double disparityFromDepth(double thetaTop, double depth, double baseline) {
  // In the plane through the y axis and the point: horizontal distance and height along +y.
  const double horizontal = depth * std::sin(thetaTop);
  const double along = depth * std::cos(thetaTop) - baseline;
  return std::atan2(horizontal, along) - thetaTop;
}

cv::Mat depthFromRowDisparity(const cv::Mat& disparityRows, double baseline) {
  CV_Assert(disparityRows.type() == CV_32F);
  const Equirect grid(disparityRows.cols, disparityRows.rows);
  cv::Mat depth(disparityRows.size(), CV_32F);
  const double radiansPerRow = kPi / grid.height;
  for (int v = 0; v < grid.height; ++v) {
    const double theta = grid.polarAngle(v);
    const float* in = disparityRows.ptr<float>(v);
    float* out = depth.ptr<float>(v);
    for (int u = 0; u < grid.width; ++u) {
      out[u] = static_cast<float>(depthFromDisparity(theta, in[u] * radiansPerRow, baseline));
    }
  }
  return depth;
}

cv::Mat rowDisparityFromDepth(const cv::Mat& depth, double baseline) {
  CV_Assert(depth.type() == CV_32F);
  const Equirect grid(depth.cols, depth.rows);
  cv::Mat disparity(depth.size(), CV_32F);
  const double rowsPerRadian = grid.height / kPi;
  for (int v = 0; v < grid.height; ++v) {
    const double theta = grid.polarAngle(v);
    const float* in = depth.ptr<float>(v);
    float* out = disparity.ptr<float>(v);
    for (int u = 0; u < grid.width; ++u) {
      out[u] = in[u] > 0.f
                   ? static_cast<float>(disparityFromDepth(theta, in[u], baseline) * rowsPerRadian)
                   : 0.f;
    }
  }
  return disparity;
}

}  // namespace rig
