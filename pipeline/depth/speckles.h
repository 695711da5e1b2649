// Removal of small disparity islands on an equirect map that wraps at the seam.
#pragma once

#include <opencv2/core.hpp>

namespace rig::depth {

// disparity: CV_32F rows, < 0 = rejected. Removes small islands of disparity unlike their
// surroundings (mismatches that passed the checks): connected regions under `maxArea` pixels
// differing by > 1 row from the rest become -1. Regions are connected across the seam
// (u = 0 and u = W - 1 are neighbours), as the panorama is.
void removeSpeckles(cv::Mat& disparity, int maxArea);

}  // namespace rig::depth
