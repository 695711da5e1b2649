// Ray casting of spheres into an equirect image: hit, occlusion, mirror / diffuse shading.
#include "pipeline/insert/sphere_insert.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/envlight/map_sampling.h"
#include "pipeline/envlight/sh_irradiance.h"

namespace rig::insert {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct PreparedSphere {
  const Sphere* sphere;
  Eigen::Vector3d axis;  // unit direction of the centre
  double cosReach;       // pixels whose centre is within this cosine of the axis may be hit
  std::optional<envlight::ShIrradiance> irradiance;
};

// Distance along the unit ray to the first intersection with the sphere, or +inf.
double hitDistance(const Eigen::Vector3d& ray, const Sphere& s) {
  const double b = ray.dot(s.centre);
  const double c = s.centre.squaredNorm() - s.radius * s.radius;
  const double discriminant = b * b - c;
  if (discriminant < 0.0) return std::numeric_limits<double>::infinity();
  const double t = b - std::sqrt(discriminant);
  return t > 0.0 ? t : std::numeric_limits<double>::infinity();
}

Eigen::Vector3f shade(const PreparedSphere& p, const Eigen::Vector3d& ray, double t) {
  const Sphere& s = *p.sphere;
  const Eigen::Vector3d normal = (ray * t - s.centre) / s.radius;
  if (s.material == Material::Mirror) {
    const Eigen::Vector3d reflected = ray - 2.0 * ray.dot(normal) * normal;
    return envlight::sampleMap(s.illumination, reflected);
  }
  return p.irradiance->irradiance(normal.normalized()) * static_cast<float>(s.albedo / kPi);
}

std::vector<PreparedSphere> prepare(const std::vector<Sphere>& spheres, const Equirect& grid) {
  std::vector<PreparedSphere> prepared;
  // Margin: half a pixel diagonal at most, as an angle (rows are pi/H apart, columns at most).
  const double margin = kPi / grid.height;
  for (size_t i = 0; i < spheres.size(); ++i) {
    const Sphere& s = spheres[i];
    const std::string name = "sphere " + std::to_string(i + 1);
    if (!s.centre.allFinite()) throw Error(name + ": centre is not finite");
    if (!(s.radius > 0.0) || !std::isfinite(s.radius)) {
      throw Error(name + ": radius " + std::to_string(s.radius) + " must be > 0");
    }
    const double distance = s.centre.norm();
    if (distance <= s.radius) {
      throw Error(name + ": radius " + std::to_string(s.radius) +
                  " m contains the camera (centre " + std::to_string(distance) + " m away)");
    }
    if (!(s.albedo >= 0.f && s.albedo <= 1.f)) {
      throw Error(name + ": albedo " + std::to_string(s.albedo) + " is not in [0, 1]");
    }
    requireEquirect(s.illumination, (name + " illumination map").c_str());
    if (s.illumination.type() != CV_32FC3) {
      throw Error(name + " illumination map: expected linear float RGB");
    }
    const double reach = std::asin(s.radius / distance) + margin;
    PreparedSphere p{&s, s.centre / distance, reach >= kPi ? -1.0 : std::cos(reach), std::nullopt};
    if (s.material == Material::Diffuse)
      p.irradiance = envlight::ShIrradiance::fromMap(s.illumination);
    prepared.push_back(std::move(p));
  }
  return prepared;
}

}  // namespace

cv::Mat insertSpheres(const cv::Mat& linearTop, const cv::Mat& depth,
                      const std::vector<Sphere>& spheres, const InsertOptions& options) {
  requireEquirect(linearTop, "top image");
  requireEquirect(depth, "depth map");
  if (linearTop.size() != depth.size()) {
    throw Error("top image and depth map differ in size (" + std::to_string(linearTop.cols) + "x" +
                std::to_string(linearTop.rows) + " vs " + std::to_string(depth.cols) + "x" +
                std::to_string(depth.rows) + ")");
  }
  if (linearTop.type() != CV_32FC3) throw Error("top image: expected linear float RGB");
  if (depth.type() != CV_32FC1) throw Error("depth map: expected one float channel");
  const Equirect grid = Equirect::of(linearTop);
  const std::vector<PreparedSphere> prepared = prepare(spheres, grid);
  const int samples = std::max(1, options.supersampling);

  cv::Mat out = linearTop.clone();
  for (int v = 0; v < grid.height; ++v) {
    const float* sceneRow = depth.ptr<float>(v);
    auto* outRow = out.ptr<cv::Vec3f>(v);
    for (int u = 0; u < grid.width; ++u) {
      const Eigen::Vector3d centreRay = grid.direction(u, v);
      const bool candidate = std::any_of(prepared.begin(), prepared.end(), [&](const auto& p) {
        return centreRay.dot(p.axis) >= p.cosReach;
      });
      if (!candidate) continue;
      const float scene = sceneRow[u];
      const double occluder = scene > 0.f && std::isfinite(scene)
                                  ? static_cast<double>(scene)
                                  : std::numeric_limits<double>::infinity();
      const Eigen::Vector3f background(outRow[u][0], outRow[u][1], outRow[u][2]);
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      int hits = 0;
      for (int sy = 0; sy < samples; ++sy) {
        for (int sx = 0; sx < samples; ++sx) {
          const Eigen::Vector3d ray =
              grid.direction(u - 0.5 + (sx + 0.5) / samples, v - 0.5 + (sy + 0.5) / samples);
          double nearest = occluder;
          const PreparedSphere* hit = nullptr;
          for (const PreparedSphere& p : prepared) {
            const double t = hitDistance(ray, *p.sphere);
            if (t < nearest) {
              nearest = t;
              hit = &p;
            }
          }
          sum += hit ? shade(*hit, ray, nearest) : background;
          hits += hit != nullptr;
        }
      }
      if (hits == 0) continue;  // untouched pixels stay bit-exact
      sum /= static_cast<float>(samples * samples);
      outRow[u] = cv::Vec3f(sum.x(), sum.y(), sum.z());
    }
  }
  return out;
}

}  // namespace rig::insert
