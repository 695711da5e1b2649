// Dual-fisheye frame -> equirect view: remap tables computed once from two lens models.
#pragma once

// Each output pixel looks up both lenses; where both see its direction the two samples are
// feathered by their angular distance to each lens rim, so the seam fades across the overlap
// instead of jumping. An optional rectifying rotation (camera frame -> rectified frame) is
// folded into the tables, so stitching and rectifying a frame is one pass of stitch().

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/lens/fisheye_lens.h"

namespace rig::lens {

struct StitchMaps {
  int frameWidth = 0, frameHeight = 0;   // the dual-fisheye frame these tables are for
  cv::Mat frontX, frontY, rearX, rearY;  // CV_32FC1 source pixels, -1 where a lens is blind
  cv::Mat frontWeight;                   // CV_32FC1 in [0, 1]; the rear gets 1 - frontWeight
  cv::Mat covered;                       // CV_8UC1, 255 where at least one lens sees
};

// Tables for an output equirect of size `output`; `rectification` maps camera-frame directions
// to the output frame (identity: the camera's own equirect).
StitchMaps buildStitchMaps(const FisheyeLens& front, const FisheyeLens& rear, int frameWidth,
                           int frameHeight, const Equirect& output,
                           const Eigen::Matrix3d& rectification = Eigen::Matrix3d::Identity());

// Stitches one frame (1 or 3 channels, 8U or 32F); the result has the frame's type, black where
// no lens sees. Throws rig::Error when the frame size differs from the tables'.
cv::Mat stitch(const StitchMaps& maps, const cv::Mat& frame);

}  // namespace rig::lens
