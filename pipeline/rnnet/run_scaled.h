// RN-Net at its training scale: bigger panoramas are reduced to `height` x 2 `height` before
// the network and its outputs brought back to the input size.
#pragma once

#include <opencv2/core.hpp>

#include "pipeline/rnnet/model.h"

namespace rig::rnnet {

// Why: the shipped nets were trained on 256x512 renders; at 512x1024 every object covers twice
// as many pixels as the network's receptive field saw in training. Measured with ground-truth
// depth on lrg360 (v2 int8, reflectance sMSE full): bedroom 0.0380 at 512x1024 vs 0.0343 at
// 256x512 upsampled, classroom 0.0131 vs 0.0102. The image is area-averaged, depth is the mean
// of its valid (non-zero) samples, reflectance is upsampled bilinearly and normals bilinearly
// then renormalised. `height` <= 0, or not below the input's height, runs at the input size.
// options.baseNormals, when given, is at the input size and reduced the same way.
Prediction runAtHeight(const Model& model, const cv::Mat& rgb, const cv::Mat& depth,
                       const RunOptions& options, int height);

// The height runAtHeight runs the net at for an input of `inputRows` rows: `height`, or 0 (the
// input's own size) when `height` <= 0 or not below `inputRows`.
int effectiveRunHeight(int height, int inputRows);

// The reductions runAtHeight uses, exposed for tests.
cv::Mat reduceDepth(const cv::Mat& depth, const cv::Size& size);
cv::Mat enlargeNormals(const cv::Mat& normal, const cv::Size& size);

}  // namespace rig::rnnet
