// Diffuse lighting from an illumination map: order-2 spherical-harmonic irradiance.
#pragma once

#include <array>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace rig::envlight {

// Irradiance is a low-pass function of the normal: nine SH coefficients of the radiance reproduce
// it to about 1-3 % for natural lighting (Ramamoorthi & Hanrahan 2001), so a diffuse object
// costs one small dot product per pixel instead of a sum over the map.
class ShIrradiance {
 public:
  // map: CV_32FC3 linear radiance equirect (any W = 2H). Larger maps are area-averaged down to
  // 32x64 first; that loses nothing at order 2.
  static ShIrradiance fromMap(const cv::Mat& map);

  // E(n) = integral of L(w) max(0, n . w) dw over the sphere, per RGB channel; n unit length.
  // Clamped at 0 (ringing of the truncated series can dip below it behind bright lights).
  Eigen::Vector3f irradiance(const Eigen::Vector3d& normal) const;

 private:
  std::array<Eigen::Vector3d, 9> radiance_{};  // SH coefficients of L, real basis, l <= 2
};

}  // namespace rig::envlight
