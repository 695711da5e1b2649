// rig.yaml: the calibration of the two-camera dual-fisheye rig, read and written with OpenCV.
#pragma once

// The file is an OpenCV FileStorage YAML document with a format version; readers refuse other
// versions, missing or malformed fields, and (when asked) a file made for another frame size.
// Per camera: serial, frame size, the front and rear lens (pipeline/lens/fisheye_lens.h) and
// their RMS reprojection errors. For the pair: the pose of the bottom camera in the top
// camera's frame, the baseline, and the rectifying rotations that turn each camera frame into
// the common frame whose +y axis points from the top camera to the bottom one.

#include <string>

#include <Eigen/Core>

#include "pipeline/lens/fisheye_lens.h"

namespace rig::calibration {

constexpr int kRigFileVersion = 1;

struct CameraCalibration {
  std::string serial;
  int frameWidth = 0;  // dual-fisheye frame, 2 S x S
  int frameHeight = 0;
  lens::FisheyeLens front, rear;
  double frontRmsPixels = 0.0;
  double rearRmsPixels = 0.0;
};

struct RigCalibration {
  std::string date;  // ISO 8601, UTC
  CameraCalibration top, bottom;
  // bottom camera frame -> top camera frame: x_top = rotation * x_bottom + translation (metres).
  Eigen::Matrix3d bottomToTopRotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d bottomToTopTranslation = Eigen::Vector3d::Zero();
  double baselineMetres = 0.0;
  // camera frame -> rectified frame, per camera.
  Eigen::Matrix3d topRectification = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d bottomRectification = Eigen::Matrix3d::Identity();
  // Quality report.
  double residualDisparityPixels = 0.0;  // median horizontal disparity after rectification
  int viewsUsed = 0;
  int viewsRejected = 0;
};

// Writes `rig` to `path` atomically; rig::Error names the path on failure.
void writeRigFile(const std::string& path, const RigCalibration& rig);

// Reads and validates `path`; rig::Error names the path and the field at fault.
RigCalibration readRigFile(const std::string& path);

// Throws rig::Error naming `path` unless `camera` was calibrated for a width x height frame.
void requireFrameSize(const CameraCalibration& camera, int width, int height,
                      const std::string& path);

}  // namespace rig::calibration
