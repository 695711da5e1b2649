// The baseline matcher: OpenCV's StereoSGBM on the transposed pair, seam padded by wrapping.
#pragma once

#include <opencv2/core.hpp>

namespace rig::depth {

// topT, bottomT: transposed 8-bit images (1 or 3 channels) of one size, top = left view.
// Returns the top disparity in the transposed frame, CV_32F, -1 where StereoSGBM gave none.
cv::Mat sgbmDisparity(const cv::Mat& topT, const cv::Mat& bottomT, int disparities);

}  // namespace rig::depth
