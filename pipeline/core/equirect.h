// Equirectangular pixel <-> direction conversions, following the conventions of DESIGN.md.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace rig {

// Pixel coordinates are OpenCV's: the centre of column i is at u = i (so DESIGN.md's
// "+0.5" appears inside these functions). Longitude lambda = 2*pi*(u + 0.5)/W - pi,
// latitude phi = pi*(v + 0.5)/H - pi/2 (positive downward).
struct Equirect {
  int width = 0;
  int height = 0;

  Equirect() = default;
  Equirect(int width, int height) : width(width), height(height) {}
  static Equirect of(const cv::Mat& image) { return {image.cols, image.rows}; }

  double longitude(double u) const;
  double latitude(double v) const;
  // Inverse of longitude()/latitude(); u is in [-0.5, W - 0.5), v in [-0.5, H - 0.5].
  double column(double longitude) const;
  double row(double latitude) const;

  // Unit direction in the camera frame (x right, y down, z forward).
  Eigen::Vector3d direction(double u, double v) const;
  // Pixel coordinates (u, v) of a non-zero direction; u wraps into [-0.5, W - 0.5).
  Eigen::Vector2d pixel(const Eigen::Vector3d& direction) const;

  // Polar angle from the +y axis (towards the bottom camera): theta = pi/2 - phi.
  double polarAngle(double v) const;
  // Solid angle of one texel of row v.
  double texelSolidAngle(double v) const;
  // Row index of "mid" region bounds: rows [midBegin, midEnd) = 72..439 at H = 512.
  int midBegin() const { return static_cast<int>(72.0 * height / 512.0 + 0.5); }
  int midEnd() const { return static_cast<int>(440.0 * height / 512.0 + 0.5); }
};

// Throws rig::Error naming `what` unless the image is non-empty with W = 2H.
void requireEquirect(const cv::Mat& image, const char* what);

// One unit direction per pixel, CV_32FC3 (x, y, z), for vectorised work over whole images.
cv::Mat directionMap(const Equirect& grid);

}  // namespace rig
