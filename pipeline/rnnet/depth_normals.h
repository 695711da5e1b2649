// The RN-Net network input: RGB + depth, plus normals from depth (core/depth_normals.h) for
// 7-channel graphs.
#pragma once

#include <opencv2/core.hpp>

#include "pipeline/rnnet/tensor.h"

namespace rig::rnnet {

// The input tensor a graph with `channels` input channels expects: 4 = RGB + depth
// (makeInputTensor), 7 = RGB + depth + normalsFromDepth(depth). Throws rig::Error otherwise.
Tensor makeNetworkInput(const cv::Mat& rgb, const cv::Mat& depth, int channels);

}  // namespace rig::rnnet
