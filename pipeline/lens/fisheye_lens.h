// Kannala-Brandt fisheye lens geometry: camera direction <-> pixel, valid beyond 180 degrees.
#pragma once

// Conventions match tools/synth/fisheye.h so a calibration can be checked against synth:
// - Lens frame: x right, y down, z along the optical axis; `rotation` maps lens-frame
//   directions to camera-frame directions (d_lens = rotation^T * d_camera).
// - theta = angle from +z, psi = atan2(y, x); radius r(theta) = focal * (theta + k1 theta^3 +
//   k2 theta^5 + k3 theta^7 + k4 theta^9); pixel = centre + r * (cos psi, sin psi).
//   With all k = 0 this is the equidistant lens of `rig synth`. Pixel centres are integers.
// - A direction is imaged when theta <= fovDegrees / 2.

#include <array>
#include <optional>

#include <Eigen/Core>

namespace rig::lens {

struct FisheyeLens {
  double fovDegrees = 195.0;
  double focal = 1.0;  // pixels per radian at the centre
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  std::array<double, 4> distortion{0.0, 0.0, 0.0, 0.0};    // k1..k4
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // lens -> camera

  // Image radius (pixels) of a ray at polar angle theta (radians).
  double radius(double theta) const;
  // Inverse of radius(); nothing when no theta in [0, fov / 2] has that radius.
  std::optional<double> polarAngle(double radius) const;

  // Pixel of a camera-frame direction, or nothing outside the field of view.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& direction) const;
  // Unit camera-frame direction of a pixel, or nothing outside the lens circle.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel) const;
};

}  // namespace rig::lens
