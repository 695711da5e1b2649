// Kannala-Brandt fisheye projection and its Newton inverse.
#include "pipeline/lens/fisheye_lens.h"

#include <algorithm>
#include <cmath>

namespace rig::lens {

namespace {
constexpr double kPi = 3.14159265358979323846;

double maxTheta(const FisheyeLens& lens) {
  return lens.fovDegrees * kPi / 360.0;
}

// d radius / d theta, used by the Newton inverse.
double radiusSlope(const FisheyeLens& lens, double theta) {
  const auto& k = lens.distortion;
  const double t2 = theta * theta;
  return lens.focal *
         (1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3]))));
}
}  // namespace

double FisheyeLens::radius(double theta) const {
  const auto& k = distortion;
  const double t2 = theta * theta;
  return focal * theta * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

std::optional<double> FisheyeLens::polarAngle(double r) const {
  const double limit = maxTheta(*this);
  // Tolerance: a pixel exactly on the rim must round-trip despite floating-point error.
  if (r < 0.0 || r > radius(limit) * (1.0 + 1e-12)) return std::nullopt;
  double theta = std::clamp(r / focal, 0.0, limit);
  for (int iteration = 0; iteration < 30; ++iteration) {
    const double slope = radiusSlope(*this, theta);
    // A non-monotonic polynomial has no unique inverse; refuse rather than guess.
    if (!(slope > 0.0)) return std::nullopt;
    const double step = (radius(theta) - r) / slope;
    theta = std::clamp(theta - step, 0.0, limit);
    if (std::abs(step) < 1e-14) break;
  }
  if (std::abs(radius(theta) - r) > 1e-9 * std::max(1.0, r)) return std::nullopt;
  return theta;
}

std::optional<Eigen::Vector2d> FisheyeLens::project(const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d d = (rotation.transpose() * direction).normalized();
  const double theta = std::acos(std::clamp(d.z(), -1.0, 1.0));
  if (theta > maxTheta(*this)) return std::nullopt;
  const double lateral = std::hypot(d.x(), d.y());
  if (lateral < 1e-15) return centre;
  return Eigen::Vector2d(centre + radius(theta) * Eigen::Vector2d(d.x(), d.y()) / lateral);
}

std::optional<Eigen::Vector3d> FisheyeLens::unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d offset = pixel - centre;
  const double r = offset.norm();
  const std::optional<double> theta = polarAngle(r);
  if (!theta) return std::nullopt;
  Eigen::Vector3d d(0, 0, 1);
  if (r > 1e-15) {
    const double s = std::sin(*theta) / r;
    d = {offset.x() * s, offset.y() * s, std::cos(*theta)};
  }
  return Eigen::Vector3d(rotation * d);
}

}  // namespace rig::lens
