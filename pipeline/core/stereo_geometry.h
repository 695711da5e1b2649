// Angular disparity <-> depth for the rectified top/bottom rig (paper Eq. 1-2, DESIGN.md).
#pragma once

#include <opencv2/core.hpp>

namespace rig {

// Depth (radial metres from the top camera) of a point at polar angle thetaTop in the top image
// with angular disparity deltaTheta = thetaBottom - thetaTop > 0; baseline b in metres.
// Eq. 2: d = b (sin thetaTop / tan deltaTheta + cos thetaTop). Returns 0 (invalid) when
// deltaTheta <= 0 or the result is not a finite positive depth.
double depthFromDisparity(double thetaTop, double deltaTheta, double baseline);

// Inverse of depthFromDisparity: the angular disparity of a point at `depth` along thetaTop.
double disparityFromDepth(double thetaTop, double depth, double baseline);

// Per-pixel versions over an equirect map. `disparityRows` is the row disparity
// v_top - v_bottom (CV_32F, pixels); returns depth CV_32F with 0 where invalid.
cv::Mat depthFromRowDisparity(const cv::Mat& disparityRows, double baseline);
// Row disparity of a depth map (CV_32F); 0 where depth is 0.
cv::Mat rowDisparityFromDepth(const cv::Mat& depth, double baseline);

}  // namespace rig
