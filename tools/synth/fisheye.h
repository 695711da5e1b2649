// The dual-fisheye camera model of `rig synth`: two equidistant lenses (r = f * theta) side by
// side in one frame, the rear lens turned 180 degrees about the vertical axis.
#pragma once

// This header is the reference geometry that calibration fits against, so it is kept small:
// - Lens frame: x right, y down, z along the optical axis. A camera-frame direction d is seen
//   by a lens as d_lens = rotation^T * d (rotation maps lens to camera directions).
// - theta = angle between d_lens and +z; psi = atan2(d_lens.y, d_lens.x);
//   pixel = centre + focal * theta * (cos psi, sin psi). Pixel centres are at integer
//   coordinates (OpenCV convention, as in Equirect).
// - A direction is imaged when theta <= fov / 2.
// - Frame: width 2 S, height S. The front lens (optical axis +z of the camera) fills the left
//   S x S square, nominal centre ((S - 1) / 2, (S - 1) / 2); the rear lens (axis -z, i.e.
//   rotation = R_y(180 deg) * misalignment) the right square, nominal centre
//   (S + (S - 1) / 2, (S - 1) / 2). Nominal focal = 0.98 * (S / 2) / (fov / 2 in radians), so the
//   lens circle almost fills its square.

#include <optional>

#include <Eigen/Core>

namespace rig::synth {

struct FisheyeLens {
  double fovDegrees = 195.0;
  double focal = 1.0;  // pixels per radian
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // lens -> camera

  // Pixel of a camera-frame direction, or nothing outside the field of view.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& direction) const;
  // Unit camera-frame direction of a pixel, or nothing outside the lens circle.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel) const;
};

struct DualFisheye {
  int lensSize = 0;  // S: the frame is 2S x S
  FisheyeLens front, rear;
};

// Nominal lenses for a frame of lens size S, moved by the given centre offsets (pixels) and
// turned by the given misalignment rotations (rotation vectors, radians, in the lens frame).
DualFisheye makeDualFisheye(int lensSize, double fovDegrees, const Eigen::Vector2d& frontOffset,
                            const Eigen::Vector2d& rearOffset, const Eigen::Vector3d& frontTilt,
                            const Eigen::Vector3d& rearTilt);

// Rotation matrix of a rotation vector (axis * angle, radians).
Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& rotationVector);
Eigen::Vector3d rotationToVector(const Eigen::Matrix3d& rotation);

}  // namespace rig::synth
