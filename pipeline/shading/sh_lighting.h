// Order-2 spherical-harmonic radiance coefficients that can be blended between probes.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace rig::shading {

// Nine real SH coefficients (l <= 2) per RGB channel, as plain floats so neighbouring probes can
// be blended linearly (irradiance is linear in them). envlight::ShIrradiance computes the same
// projection for one map but keeps its coefficients private.
struct ShRadiance {
  std::array<float, 27> c{};  // coefficient k of channel ch at c[3 * k + ch]
};

// Per texel of one map size, the nine basis values times the texel's solid angle: the
// projection of a map is then one 9x3 multiply-add per texel.
class ShProjector {
 public:
  explicit ShProjector(cv::Size mapSize);
  // map: CV_32FC3 of the size given at construction.
  ShRadiance project(const cv::Mat& map) const;
  cv::Size mapSize() const { return size_; }

 private:
  cv::Size size_;
  std::vector<float> weightedBasis_;  // 9 per texel
};

// S(n) = E(n) / pi, E = the cosine-lobe convolution of the radiance (factors pi, 2pi/3, pi/4),
// clamped at 0 (the truncated series can ring below zero). normal: unit length.
Eigen::Vector3f shShading(const ShRadiance& radiance, const Eigen::Vector3f& normal);

}  // namespace rig::shading
