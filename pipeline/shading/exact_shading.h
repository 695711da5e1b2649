// The exact diffuse shading sum over one illumination map: the reference for the fast path.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "pipeline/envlight/near_field_light.h"

namespace rig::shading {

// S(n) = (1/pi) sum_j L_j max(l_j . n, 0) dw_j over the texels j of an equirect map, l_j the
// texel-centre direction and dw_j its solid angle: irradiance / pi, the same normalisation as
// rig synth's shading (image = reflectance * shading). Tables are built once per map size.
class CosineSum {
 public:
  explicit CosineSum(cv::Size mapSize);
  // map: CV_32FC3 linear radiance of the constructor's size; normal: unit length.
  Eigen::Vector3f shading(const cv::Mat& map, const Eigen::Vector3f& normal) const;
  cv::Size mapSize() const { return size_; }

 private:
  cv::Size size_;
  std::vector<float> x_, y_, z_;   // texel directions, row-major
  std::vector<float> solidAngle_;  // per row
};

// Brute force for one pixel: the full illumination map of `mapSize` at probePoint(point,
// normal) from `light`, then the exact sum. What the paper computes per pixel (at 32x64).
Eigen::Vector3f exactShading(const envlight::NearFieldLight& light, const Eigen::Vector3f& point,
                             const Eigen::Vector3f& normal, cv::Size mapSize);

}  // namespace rig::shading
