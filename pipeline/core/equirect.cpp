// Equirectangular pixel <-> direction conversions.
#include "pipeline/core/equirect.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pipeline/core/error.h"

namespace rig {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double Equirect::longitude(double u) const {
  return 2.0 * kPi * (u + 0.5) / width - kPi;
}
double Equirect::latitude(double v) const {
  return kPi * (v + 0.5) / height - kPi / 2.0;
}
double Equirect::column(double lon) const {
  return (lon + kPi) * width / (2.0 * kPi) - 0.5;
}
double Equirect::row(double lat) const {
  return (lat + kPi / 2.0) * height / kPi - 0.5;
}

Eigen::Vector3d Equirect::direction(double u, double v) const {
  const double lon = longitude(u);
  const double lat = latitude(v);
  return {std::cos(lat) * std::sin(lon), std::sin(lat), std::cos(lat) * std::cos(lon)};
}

Eigen::Vector2d Equirect::pixel(const Eigen::Vector3d& d) const {
  const double n = d.norm();
  const double lat = std::asin(std::clamp(d.y() / n, -1.0, 1.0));
  const double lon = std::atan2(d.x(), d.z());
  double u = column(lon);
  if (u >= width - 0.5) u -= width;  // atan2 returns +pi for the seam; keep the half-open range
  return {u, row(lat)};
}

double Equirect::polarAngle(double v) const {
  return kPi / 2.0 - latitude(v);
}

double Equirect::texelSolidAngle(double v) const {
  const double dLon = 2.0 * kPi / width;
  const double lat0 = latitude(v - 0.5);
  const double lat1 = latitude(v + 0.5);
  return dLon * (std::sin(lat1) - std::sin(lat0));
}

void requireEquirect(const cv::Mat& image, const char* what) {
  if (image.empty()) throw Error(std::string(what) + ": empty image");
  if (image.cols != 2 * image.rows) {
    throw Error(std::string(what) + ": not an equirect image (" + std::to_string(image.cols) + "x" +
                std::to_string(image.rows) + ", width must be twice the height)");
  }
}

cv::Mat directionMap(const Equirect& grid) {
  cv::Mat map(grid.height, grid.width, CV_32FC3);
  for (int v = 0; v < grid.height; ++v) {
    auto* row = map.ptr<cv::Vec3f>(v);
    for (int u = 0; u < grid.width; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      row[u] = cv::Vec3f(static_cast<float>(d.x()), static_cast<float>(d.y()),
                         static_cast<float>(d.z()));
    }
  }
  return map;
}

}  // namespace rig
