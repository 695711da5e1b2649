// Surface normals from a depth panorama: RN-Net's input and normal base, and the stand-in for
// RN-Net's normals when no model is used.
#pragma once

#include <opencv2/core.hpp>

namespace rig {

// CV_32F radial depth (metres, W = 2H) -> CV_32FC3 unit normals in the camera frame, facing the
// camera. P = depth * direction; along the width (wrapping at the seam) and the height (no wrap)
// the neighbour with the closer depth gives the difference, so normals do not smear across depth
// edges; n = unit(du x dv), turned to face the camera. The twin of tools/rnnet/geometry.py (same
// rule, same result to float rounding), which computes the training inputs. Pixels whose depth,
// or both neighbours along an axis, are not positive and finite get (0, 0, 0). Throws rig::Error
// for an empty, non-CV_32F or non-2:1 depth map.
cv::Mat normalsFromDepth(const cv::Mat& depth);

}  // namespace rig
