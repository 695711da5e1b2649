// Camera rendering: ray casting through the scene and light map lookups.
#include "tools/synth/renderer.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/parallel_for.h"
#include "tools/synth/glossy_lights.h"
#include "tools/synth/specular_finish.h"

namespace rig::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Sample {
  Eigen::Vector3f reflectance = Eigen::Vector3f::Zero();
  Eigen::Vector3f shading = Eigen::Vector3f::Zero();
  Eigen::Vector3f specular = Eigen::Vector3f::Zero();  // radiance = reflectance . shading + this

  Eigen::Vector3f radiance() const { return reflectance.cwiseProduct(shading) + specular; }
};

// Diffuse radiance arriving along a ray (one bounce: what the light maps give there). With
// `skipEmitters` an emitter gives nothing (emittersInLobe has counted it); it still hides
// what is behind it.
Eigen::Vector3f incomingRadiance(const Scene& scene, const LightMap& lights, const Ray& ray,
                                 double blur, bool skipEmitters) {
  const auto hit = scene.bvh.closestHit(ray, 1e-6, 1e30);
  if (!hit) return Eigen::Vector3f::Zero();
  const Primitive& p = scene.primitives[hit->primitive];
  if (p.emits()) return skipEmitters ? Eigen::Vector3f::Zero() : p.emission;
  // A blurred reflection shows no detail finer than the blur's footprint there.
  const double footprint = hit->distance * std::max(blur, 0.01);
  return surfaceAlbedo(scene, *hit, footprint).cast<float>().cwiseProduct(lights.shading(*hit));
}

// The clear-coat reflection of a material with Material::specular > 0. `jitter` in
// [-0.5, 0.5]^2 (blurOffset) places the sample's mirror direction in the blur disk, so the
// supersamples of a pixel average a blurred reflection; emitters are integrated over the lobe
// instead when `integrateEmitters` (glossy_lights.h).
Eigen::Vector3f specularReflection(const Scene& scene, const LightMap& lights, const Ray& ray,
                                   const Hit& hit, const Material& material,
                                   const Eigen::Vector3f& shading, const Eigen::Vector2d& jitter,
                                   bool integrateEmitters) {
  Eigen::Vector3d normal = hit.normal;
  if (normal.dot(ray.direction) > 0.0) normal = -normal;
  const double cosine = -normal.dot(ray.direction);
  const double fresnel = schlickFresnel(material.specular, cosine);
  // The rough sheen sees about the cosine-weighted incident light, the shading itself; its
  // grazing Fresnel rise is mostly lost to the roughness (masking), so only a quarter is kept.
  const double sheen = material.specular + 0.25 * (fresnel - material.specular);
  Eigen::Vector3f reflection = static_cast<float>((1.0 - material.gloss) * sheen) * shading;
  if (material.gloss <= 0.0) return reflection;
  const Eigen::Vector3d mirror = ray.direction + 2.0 * cosine * normal;
  const Eigen::Matrix3d frame = frameFromNormal(
      mirror, std::fabs(mirror.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  Eigen::Vector3d direction =
      (mirror + 2.0 * material.glossBlur * (jitter.x() * frame.col(0) + jitter.y() * frame.col(1)))
          .normalized();
  if (direction.dot(normal) <= 0.0) direction = mirror;  // never into the surface
  const Ray reflected{hit.point + 1e-4 * normal, direction};
  Eigen::Vector3f incoming =
      incomingRadiance(scene, lights, reflected, material.glossBlur, integrateEmitters);
  if (integrateEmitters) {
    GlossLobe lobe;
    lobe.origin = reflected.origin;
    lobe.normal = normal;
    lobe.frame = frame;
    lobe.halfWidth = material.glossBlur;
    incoming += emittersInLobe(scene, lobe);
  }
  reflection += static_cast<float>(material.gloss * fresnel) * incoming;
  return reflection;
}

// `sampleAngle` is the angular spacing of the samples (radians), which with the distance and
// the obliquity of the surface gives the footprint the texture is band-limited to.
Sample shade(const Scene& scene, const LightMap& lights, const Ray& ray, double sampleAngle,
             const Eigen::Vector2d& jitter, bool integrateEmitters) {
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
    const Material& material = scene.materials[p.material];
    if (material.specular > 0.0) {
      sample.specular = specularReflection(scene, lights, ray, *hit, material, sample.shading,
                                           jitter, integrateEmitters);
    }
  }
  return sample;
}

// Where in the blur disk sample (i, j) of pixel (x, y) looks: its stratum of the pixel's n x n
// grid, plus a hashed offset inside it, so a small lamp reflected in a glossy surface becomes
// a noisy blur rather than n x n sharp copies. In [-0.5, 0.5]^2.
Eigen::Vector2d blurOffset(int x, int y, int i, int j, int n) {
  uint32_t h = static_cast<uint32_t>(x) * 73856093u ^ static_cast<uint32_t>(y) * 19349663u ^
               static_cast<uint32_t>(i * 31 + j) * 83492791u;
  auto next = [&h]() {
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return (h & 0xffffffu) / 16777216.0;
  };
  const double a = next(), b = next();
  return {(i + a) / n - 0.5, (j + b) / n - 0.5};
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
          const Sample s = shade(scene, lights, ray, sampleAngle, blurOffset(u, v, i, j, n),
                                 settings.integrateEmitters);
          radiance += s.radiance();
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
          const Eigen::Vector2d offset((i + 0.5) / n - 0.5, (j + 0.5) / n - 0.5);
          const auto direction = lens.unproject(Eigen::Vector2d(x, y) + offset);
          if (!direction) continue;
          const Sample s =
              shade(scene, lights, {view.origin, view.rotation * *direction}, sampleAngle,
                    blurOffset(x, y, i, j, n), settings.integrateEmitters);
          radiance += s.radiance();
        }
      }
      frame.at<cv::Vec3f>(y, x) = toVec(radiance * weight);
    }
  });
  return frame;
}

}  // namespace rig::synth
