// A ray-traced test scene for the depth tests: a textured box room with a sphere, seen by the rig.
#include "tests/depth/synthetic_pair.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "pipeline/core/equirect.h"

namespace rig::depth::testing {

namespace {

// Room walls (x, y, z extents, y down: ceiling at y = -1.1, floor at y = 1.4) and sphere.
const Eigen::Vector3d kRoomMin(-2.2, -1.1, -2.6);
const Eigen::Vector3d kRoomMax(2.5, 1.4, 2.0);
const Eigen::Vector3d kSphereCentre(0.4, 0.1, 1.0);
constexpr double kSphereRadius = 0.35;

double hashNoise(int x, int y, int z) {
  uint32_t h = static_cast<uint32_t>(x) * 73856093u ^ static_cast<uint32_t>(y) * 19349663u ^
               static_cast<uint32_t>(z) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return (h & 0xffff) / 65535.0;
}

// Trilinear value noise with cells of `cell` metres.
double valueNoise(const Eigen::Vector3d& p, double cell) {
  const Eigen::Vector3d q = p / cell;
  const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y())),
            z = static_cast<int>(std::floor(q.z()));
  const double fx = q.x() - x, fy = q.y() - y, fz = q.z() - z;
  double sum = 0;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    const double w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy) * (dz ? fz : 1 - fz);
    sum += w * hashNoise(x + dx, y + dy, z + dz);
  }
  return sum;
}

cv::Vec3b shade(const Eigen::Vector3d& point, bool onSphere) {
  const double t = 0.55 * valueNoise(point, 0.04) + 0.3 * valueNoise(point, 0.13) +
                   0.15 * valueNoise(point, 0.4);
  const double base = onSphere ? 0.35 : 0.15;
  const double grey = std::clamp(base + 0.6 * t, 0.0, 1.0) * 255.0;
  return {static_cast<uint8_t>(grey), static_cast<uint8_t>(grey * 0.9),
          static_cast<uint8_t>(grey * 0.8)};
}

// Distance along the unit ray from `origin` to the sphere, or infinity.
double hitSphere(const Eigen::Vector3d& origin, const Eigen::Vector3d& ray) {
  const Eigen::Vector3d oc = origin - kSphereCentre;
  const double b = oc.dot(ray);
  const double c = oc.squaredNorm() - kSphereRadius * kSphereRadius;
  const double disc = b * b - c;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = -b - std::sqrt(disc);
  return t > 1e-9 ? t : std::numeric_limits<double>::infinity();
}

// Distance along the unit ray from inside the room to its walls.
double hitRoom(const Eigen::Vector3d& origin, const Eigen::Vector3d& ray) {
  double t = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(ray[axis]) < 1e-12) continue;
    const double wall = ray[axis] > 0 ? kRoomMax[axis] : kRoomMin[axis];
    t = std::min(t, (wall - origin[axis]) / ray[axis]);
  }
  return t;
}

struct Hit {
  double distance;
  bool sphere;
};

Hit trace(const Eigen::Vector3d& origin, const Eigen::Vector3d& ray, bool withSphere) {
  const double room = hitRoom(origin, ray);
  const double ball = withSphere ? hitSphere(origin, ray) : room + 1;
  return ball < room ? Hit{ball, true} : Hit{room, false};
}

}  // namespace

SyntheticPair renderSyntheticPair(int height, double baseline, bool sphere) {
  const Equirect grid(2 * height, height);
  SyntheticPair pair;
  pair.top.create(height, grid.width, CV_8UC3);
  pair.bottom.create(height, grid.width, CV_8UC3);
  pair.depth.create(height, grid.width, CV_32F);
  pair.occluded = cv::Mat::zeros(height, grid.width, CV_8U);
  const Eigen::Vector3d bottomCentre(0, baseline, 0);
  // 2 x 2 samples per pixel so the texture is not aliased differently in the two views.
  constexpr int samples = 2;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < grid.width; ++u) {
      for (int camera = 0; camera < 2; ++camera) {
        const Eigen::Vector3d origin = camera == 0 ? Eigen::Vector3d::Zero() : bottomCentre;
        cv::Vec3d colour(0, 0, 0);
        for (int s = 0; s < samples * samples; ++s) {
          const double su = u + ((s % samples) + 0.5) / samples - 0.5;
          const double sv = v + ((s / samples) + 0.5) / samples - 0.5;
          const Eigen::Vector3d ray = grid.direction(su, sv);
          const Hit hit = trace(origin, ray, sphere);
          const cv::Vec3b c = shade(origin + hit.distance * ray, hit.sphere);
          colour += cv::Vec3d(c[0], c[1], c[2]);
        }
        colour /= samples * samples;
        cv::Mat& image = camera == 0 ? pair.top : pair.bottom;
        image.at<cv::Vec3b>(v, u) =
            cv::Vec3b(static_cast<uint8_t>(colour[0] + 0.5), static_cast<uint8_t>(colour[1] + 0.5),
                      static_cast<uint8_t>(colour[2] + 0.5));
      }
      const Eigen::Vector3d ray = grid.direction(u, v);
      const Hit hit = trace(Eigen::Vector3d::Zero(), ray, sphere);
      const Eigen::Vector3d point = hit.distance * ray;
      pair.depth.at<float>(v, u) = static_cast<float>(hit.distance);
      // Hidden from the bottom camera when something is nearer along its ray to the point.
      const Eigen::Vector3d towards = point - bottomCentre;
      const Hit seen = trace(bottomCentre, towards.normalized(), sphere);
      if (seen.distance < towards.norm() - 1e-3) pair.occluded.at<uint8_t>(v, u) = 255;
    }
  }
  return pair;
}

}  // namespace rig::depth::testing
