// The PNG encoding of unit normals, shared with the paper's published data (lrg360 README).
#pragma once

#include <opencv2/core.hpp>

namespace rig {

// PNG value m = png/255*2-1 in R,G,B order holds (n_z, -n_y, -n_x), n in the camera frame of
// DESIGN.md. Our normal.png previews use the same encoding so they compare with the paper's.
cv::Mat encodeNormalPng(const cv::Mat& normals);  // CV_32FC3 (x, y, z) -> CV_8UC3 RGB
// CV_8UC3 RGB -> CV_32FC3 unit normals; pixels whose code is far from unit length
// (| |m| - 1 | > 0.3, e.g. a black background) become (0, 0, 0), meaning "no normal".
cv::Mat decodeNormalPng(const cv::Mat& png);

}  // namespace rig
