// The RN-Net normal base: normals from the depth panorama, and the 7-channel network input.
#pragma once

#include <opencv2/core.hpp>

#include "pipeline/rnnet/tensor.h"

namespace rig::rnnet {

// CV_32F radial depth (metres) -> CV_32FC3 unit normals in the camera frame, facing the camera.
// The twin of tools/rnnet/geometry.py (same rule, same result to float rounding): P = depth *
// direction; along width (wrapping) and height (no wrap) the neighbour with the closer depth
// gives the difference, so normals do not smear across depth edges; n = unit(du x dv), turned
// to face the camera. Pixels whose depth (or both neighbours along an axis) is not positive and
// finite get (0, 0, 0). Throws rig::Error for an empty or non-CV_32F depth.
cv::Mat depthNormals(const cv::Mat& depth);

// The input tensor a graph with `channels` input channels expects: 4 = RGB + depth
// (makeInputTensor), 7 = RGB + depth + depthNormals(depth). Throws rig::Error otherwise.
Tensor makeNetworkInput(const cv::Mat& rgb, const cv::Mat& depth, int channels);

}  // namespace rig::rnnet
