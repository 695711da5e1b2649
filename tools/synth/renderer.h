// Camera rendering of `rig synth`: equirect images and ground-truth maps, probes, fisheye frames.
#pragma once

// Image formation (per camera ray sample): radiance = reflectance * shading, where a diffuse
// surface has reflectance = its albedo and shading = the light map lookup (E / pi), and an
// emitter has reflectance = 1 and shading = its emitted radiance. Radiance, reflectance and
// shading are averaged over the same n x n sub-pixel samples (anti-aliasing), so
// radiance = reflectance * shading holds exactly per sample and up to the within-pixel
// covariance of the two per pixel. Depth and normal come from the single pixel-centre ray.

#include <opencv2/core.hpp>

#include "pipeline/core/equirect.h"
#include "tools/synth/fisheye.h"
#include "tools/synth/lightmap.h"
#include "tools/synth/scene.h"

namespace rig::synth {

struct CameraView {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // camera -> top camera frame
};

struct EquirectLayers {
  cv::Mat radiance, reflectance, shading;  // CV_32FC3, linear RGB
  cv::Mat depth;                           // CV_32FC1 radial metres (0 = ray escaped)
  cv::Mat normal;                          // CV_32FC3 unit, camera frame, facing the camera
};

struct RenderSettings {
  int supersample = 2;  // n x n samples per pixel
  int threads = 2;
  // Glossy reflections integrate the emitters over their lobe (glossy_lights.h); off, only
  // the jittered rays see them: speckled, kept as the tests' reference.
  bool integrateEmitters = true;
};

// Renders the equirect view; depth and normal only when `groundTruth`.
EquirectLayers renderEquirect(const Scene& scene, const LightMap& lights, const CameraView& view,
                              const Equirect& grid, const RenderSettings& settings,
                              bool groundTruth);

// Linear radiance of a dual-fisheye frame (2S x S); pixels outside both circles are black.
cv::Mat renderFisheye(const Scene& scene, const LightMap& lights, const CameraView& view,
                      const DualFisheye& lenses, const RenderSettings& settings);

}  // namespace rig::synth
