// The PNG encoding of unit normals, shared with the paper's published data (lrg360 README).
#pragma once

#include <opencv2/core.hpp>

namespace rig {

// PNG value m = png/255*2-1 in R,G,B order holds (n_z, -n_y, -n_x), n in the camera frame of
// DESIGN.md. Our normal.png previews use the same encoding so they compare with the paper's.
cv::Mat encodeNormalPng(const cv::Mat& normals);  // CV_32FC3 (x, y, z) -> CV_8UC3 RGB
// CV_8UC3 RGB -> CV_32FC3 unit normals. A code is a normal when | |m| - 1 | <= 0.5, then it is
// normalised; others (black |m| = 1.73, grey |m| = 0) become (0, 0, 0), meaning "no normal".
// The wide tolerance is measured: lrg360's normal_gt.png is anti-aliased, its silhouette pixels
// average two normals (|m| down to ~0.5) and are real ground truth; a tolerance of 0.3 drops
// 1.8% of bedroom's pixels and scores the paper's results 0.5 degrees better than published,
// 0.5 reproduces the published scores (an average of normals > 120 degrees apart has no
// meaningful direction anyway).
inline constexpr float kNormalCodeTolerance = 0.5f;
cv::Mat decodeNormalPng(const cv::Mat& png);

}  // namespace rig
