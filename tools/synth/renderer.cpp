// Camera rendering: ray casting through the scene and light map lookups.
#include "tools/synth/renderer.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/parallel_for.h"

namespace rig::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Sample {
  Eigen::Vector3f reflectance = Eigen::Vector3f::Zero();
  Eigen::Vector3f shading = Eigen::Vector3f::Zero();
};

// `sampleAngle` is the angular spacing of the samples (radians), which with the distance and
// the obliquity of the surface gives the footprint the texture is band-limited to.
Sample shade(const Scene& scene, const LightMap& lights, const Ray& ray, double sampleAngle) {
  Sample sample;
  const auto hit = scene.bvh.closestHit(ray, 1e-6, 1e30);
  if (!hit) return sample;
  const Primitive& p = scene.primitives[hit->primitive];
  if (p.emits()) {
    sample.reflectance = Eigen::Vector3f::Ones();
    sample.shading = p.emission;
  } else {
    // Obliquity stretches the footprint along one axis; an isotropic filter uses a bounded
    // stretch so grazing floors blur a little rather than alias.
    const double obliquity = std::max(std::fabs(hit->normal.dot(ray.direction)), 0.3);
    const double footprint = hit->distance * sampleAngle / obliquity;
    sample.reflectance = surfaceAlbedo(scene, *hit, footprint).cast<float>();
    sample.shading = lights.shading(*hit);
  }
  return sample;
}

cv::Vec3f toVec(const Eigen::Vector3f& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

EquirectLayers renderEquirect(const Scene& scene, const LightMap& lights, const CameraView& view,
                              const Equirect& grid, const RenderSettings& settings,
                              bool groundTruth) {
  EquirectLayers out;
  out.radiance.create(grid.height, grid.width, CV_32FC3);
  out.reflectance.create(grid.height, grid.width, CV_32FC3);
  out.shading.create(grid.height, grid.width, CV_32FC3);
  if (groundTruth) {
    out.depth.create(grid.height, grid.width, CV_32FC1);
    out.normal.create(grid.height, grid.width, CV_32FC3);
  }
  const int n = settings.supersample;
  const float weight = 1.f / static_cast<float>(n * n);
  const double sampleAngle = kPi / grid.height / n;
  parallelFor(grid.height, settings.threads, 1, [&](int v) {
    for (int u = 0; u < grid.width; ++u) {
      Eigen::Vector3f radiance = Eigen::Vector3f::Zero(), reflectance = radiance,
                      shading = radiance;
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const double du = (i + 0.5) / n - 0.5, dv = (j + 0.5) / n - 0.5;
          const Ray ray{view.origin, view.rotation * grid.direction(u + du, v + dv)};
          const Sample s = shade(scene, lights, ray, sampleAngle);
          radiance += s.reflectance.cwiseProduct(s.shading);
          reflectance += s.reflectance;
          shading += s.shading;
        }
      }
      out.radiance.at<cv::Vec3f>(v, u) = toVec(radiance * weight);
      out.reflectance.at<cv::Vec3f>(v, u) = toVec(reflectance * weight);
      out.shading.at<cv::Vec3f>(v, u) = toVec(shading * weight);
      if (!groundTruth) continue;
      const Eigen::Vector3d direction = view.rotation * grid.direction(u, v);
      const auto hit = scene.bvh.closestHit({view.origin, direction}, 1e-6, 1e30);
      float depth = 0.f;
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      if (hit) {
        depth = static_cast<float>(hit->distance);
        Eigen::Vector3d n = hit->normal;
        if (n.dot(direction) > 0.0) n = -n;  // face the camera (thin quads seen from behind)
        normal = (view.rotation.transpose() * n).normalized().cast<float>();
      }
      out.depth.at<float>(v, u) = depth;
      out.normal.at<cv::Vec3f>(v, u) = toVec(normal);
    }
  });
  return out;
}

cv::Mat renderFisheye(const Scene& scene, const LightMap& lights, const CameraView& view,
                      const DualFisheye& lenses, const RenderSettings& settings) {
  const int size = lenses.lensSize;
  cv::Mat frame(size, 2 * size, CV_32FC3);
  const int n = settings.supersample;
  const float weight = 1.f / static_cast<float>(n * n);
  const double sampleAngle = 1.0 / lenses.front.focal / n;
  parallelFor(size, settings.threads, 1, [&](int y) {
    for (int x = 0; x < 2 * size; ++x) {
      const FisheyeLens& lens = x < size ? lenses.front : lenses.rear;
      Eigen::Vector3f radiance = Eigen::Vector3f::Zero();
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector2d pixel(x + (i + 0.5) / n - 0.5, y + (j + 0.5) / n - 0.5);
          const auto direction = lens.unproject(pixel);
          if (!direction) continue;
          const Sample s =
              shade(scene, lights, {view.origin, view.rotation * *direction}, sampleAngle);
          radiance += s.reflectance.cwiseProduct(s.shading);
        }
      }
      frame.at<cv::Vec3f>(y, x) = toVec(radiance * weight);
    }
  });
  return frame;
}

}  // namespace rig::synth
