// Equidistant dual-fisheye projection of `rig synth`.
#include "tools/synth/fisheye.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace rig::synth {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

std::optional<Eigen::Vector2d> FisheyeLens::project(const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d d = (rotation.transpose() * direction).normalized();
  const double theta = std::acos(std::clamp(d.z(), -1.0, 1.0));
  if (theta > fovDegrees * kPi / 360.0) return std::nullopt;
  const double radial = std::hypot(d.x(), d.y());
  if (radial < 1e-15) return centre;
  return Eigen::Vector2d(centre + focal * theta * Eigen::Vector2d(d.x(), d.y()) / radial);
}

std::optional<Eigen::Vector3d> FisheyeLens::unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d offset = pixel - centre;
  const double r = offset.norm();
  const double theta = r / focal;
  if (theta > fovDegrees * kPi / 360.0) return std::nullopt;
  Eigen::Vector3d d(0, 0, 1);
  if (r > 1e-15) {
    const double s = std::sin(theta) / r;
    d = {offset.x() * s, offset.y() * s, std::cos(theta)};
  }
  return Eigen::Vector3d(rotation * d);
}

DualFisheye makeDualFisheye(int lensSize, double fovDegrees, const Eigen::Vector2d& frontOffset,
                            const Eigen::Vector2d& rearOffset, const Eigen::Vector3d& frontTilt,
                            const Eigen::Vector3d& rearTilt) {
  DualFisheye rig;
  rig.lensSize = lensSize;
  const double half = 0.5 * (lensSize - 1);
  const double focal = 0.98 * (lensSize / 2.0) / (fovDegrees * kPi / 360.0);
  rig.front.fovDegrees = rig.rear.fovDegrees = fovDegrees;
  rig.front.focal = rig.rear.focal = focal;
  rig.front.centre = Eigen::Vector2d(half, half) + frontOffset;
  rig.rear.centre = Eigen::Vector2d(lensSize + half, half) + rearOffset;
  rig.front.rotation = rotationFromVector(frontTilt);
  const Eigen::Matrix3d yaw180 =
      Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY()).toRotationMatrix();
  rig.rear.rotation = yaw180 * rotationFromVector(rearTilt);
  return rig;
}

Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Eigen::Vector3d rotationToVector(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.axis() * aa.angle();
}

}  // namespace rig::synth
