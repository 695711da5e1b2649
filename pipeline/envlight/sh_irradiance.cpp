// SH projection of an equirect radiance map and the cosine-lobe convolution of it.
#include "pipeline/envlight/sh_irradiance.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"

namespace rig::envlight {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Real spherical harmonics up to l = 2 at a unit direction.
std::array<double, 9> basis(const Eigen::Vector3d& d) {
  const double x = d.x(), y = d.y(), z = d.z();
  return {0.282094792,
          0.488602512 * y,
          0.488602512 * z,
          0.488602512 * x,
          1.092548431 * x * y,
          1.092548431 * y * z,
          0.315391565 * (3.0 * z * z - 1.0),
          1.092548431 * x * z,
          0.546274215 * (x * x - y * y)};
}

// Cosine-lobe convolution factors per band: pi, 2pi/3, pi/4.
constexpr double kBand[9] = {kPi,       2.0 * kPi / 3.0, 2.0 * kPi / 3.0, 2.0 * kPi / 3.0,
                             kPi / 4.0, kPi / 4.0,       kPi / 4.0,       kPi / 4.0,
                             kPi / 4.0};

}  // namespace

ShIrradiance ShIrradiance::fromMap(const cv::Mat& map) {
  requireEquirect(map, "illumination map");
  if (map.type() != CV_32FC3) throw Error("illumination map: expected linear float RGB");
  cv::Mat small = map;
  if (map.rows > 32) cv::resize(map, small, cv::Size(64, 32), 0, 0, cv::INTER_AREA);
  const Equirect grid = Equirect::of(small);
  ShIrradiance sh;
  sh.radiance_.fill(Eigen::Vector3d::Zero());  // Eigen vectors are not zeroed by default
  for (int v = 0; v < small.rows; ++v) {
    const double solidAngle = grid.texelSolidAngle(v);
    const auto* row = small.ptr<cv::Vec3f>(v);
    for (int u = 0; u < small.cols; ++u) {
      const std::array<double, 9> y = basis(grid.direction(u, v));
      const Eigen::Vector3d radiance(row[u][0], row[u][1], row[u][2]);
      for (int k = 0; k < 9; ++k) sh.radiance_[k] += radiance * (y[k] * solidAngle);
    }
  }
  return sh;
}

Eigen::Vector3f ShIrradiance::irradiance(const Eigen::Vector3d& normal) const {
  const std::array<double, 9> y = basis(normal);
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (int k = 0; k < 9; ++k) e += radiance_[k] * (kBand[k] * y[k]);
  return e.cwiseMax(0.0).cast<float>();
}

}  // namespace rig::envlight
