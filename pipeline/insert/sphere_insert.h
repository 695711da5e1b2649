// Inserting virtual spheres (mirror or diffuse) into the top equirect image, lit by
// illumination maps and occluded by the scene depth: the paper's AR demonstration.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace rig::insert {

enum class Material { Mirror, Diffuse };

struct Sphere {
  Eigen::Vector3d centre;  // top camera frame, metres
  double radius = 0.1;     // metres
  Material material = Material::Mirror;
  float albedo = 0.8f;  // diffuse reflectance (Diffuse only)
  // CV_32FC3 linear illumination map at the centre (any W = 2H). A small sphere sees the scene
  // from about its centre, so one map serves every point of its surface.
  cv::Mat illumination;
};

struct InsertOptions {
  // Rays per pixel side over the pixels the spheres may touch, so silhouettes and the
  // reflections are anti-aliased.
  int supersampling = 4;
};

// Returns the composite, linear RGB (CV_32FC3) of linearTop's size. A ray of the top image
// shows a sphere when it hits one before the scene depth of its pixel (no depth = no occluder).
// Throws rig::Error for mismatched sizes, a non-2:1 image, a bad radius, a sphere that contains
// the camera, or a missing map.
cv::Mat insertSpheres(const cv::Mat& linearTop, const cv::Mat& depth,
                      const std::vector<Sphere>& spheres, const InsertOptions& options = {});

}  // namespace rig::insert
