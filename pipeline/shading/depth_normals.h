// Surface normals from a depth map by finite differences, the stand-in until RN-Net's normals.
#pragma once

#include <opencv2/core.hpp>

namespace rig::shading {

// depth: CV_32F radial metres (0 or non-finite = invalid), W = 2H. Returns CV_32FC3 unit normals
// in the camera frame facing the camera (n . X <= 0), (0, 0, 0) where depth is invalid or no
// neighbour is usable. Each tangent uses the one-sided difference towards the neighbour whose
// depth is closer to the pixel's own, so normals do not bend across depth edges; columns wrap
// across the seam. Throws rig::Error for a depth map that is not CV_32F or not 2:1.
cv::Mat normalsFromDepth(const cv::Mat& depth);

}  // namespace rig::shading
