// Small synthetic captures with known geometry for the envlight and insertion tests.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "pipeline/core/equirect.h"

namespace rig::test {

// Colour of a direction (unit vector): smooth, distinct along every axis, positive.
inline cv::Vec3f directionColor(const Eigen::Vector3d& d) {
  return cv::Vec3f(static_cast<float>(0.5 + 0.4 * d.x()), static_cast<float>(0.5 + 0.4 * d.y()),
                   static_cast<float>(0.5 + 0.4 * d.z()));
}

struct SyntheticCapture {
  cv::Mat linear;  // CV_32FC3
  cv::Mat depth;   // CV_32F
};

// The camera at the centre of a sphere of radius R whose surface at direction d has colour
// directionColor(d).
inline SyntheticCapture sphereRoom(int height, double radius) {
  const Equirect grid(2 * height, height);
  SyntheticCapture c{cv::Mat(height, 2 * height, CV_32FC3),
                     cv::Mat(height, 2 * height, CV_32F, cv::Scalar(radius))};
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < 2 * height; ++u)
      c.linear.at<cv::Vec3f>(v, u) = directionColor(grid.direction(u, v));
  }
  return c;
}

// The point where the ray from `from` along unit `direction` leaves a sphere of radius R around
// the origin (`from` inside it).
inline Eigen::Vector3d exitPoint(const Eigen::Vector3d& from, const Eigen::Vector3d& direction,
                                 double radius) {
  const double b = from.dot(direction);
  const double t = -b + std::sqrt(b * b - from.squaredNorm() + radius * radius);
  return from + t * direction;
}

}  // namespace rig::test
