// Sub-pixel disparity refinement by Gauss-Newton intensity alignment of small windows.
#pragma once

#include <opencv2/core.hpp>

namespace rig::depth {

// The aggregated census cost locks disparities to whole pixels (its parabola peak is biased
// towards integers), which at 10 px of disparity is a 5% depth error. This refines each valid
// disparity (> 0) of `disparityT` in place by minimising the squared intensity difference
// between a (2 radius + 1)^2 window of topT at x and of bottomT at x - d, a few Gauss-Newton
// steps, each change bounded to one pixel in total. Images are transposed (rows wrap at the
// seam), CV_32F grey, smoothed. Windows without enough gradient keep their disparity.
void refineSubpixel(const cv::Mat& topT, const cv::Mat& bottomT, cv::Mat& disparityT, int radius,
                    int iterations);

}  // namespace rig::depth
