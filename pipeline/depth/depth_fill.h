// Filling depth holes: occlusions along the disparity direction, the polar caps, edge-aware pass.
#pragma once

#include <opencv2/core.hpp>

namespace rig::depth {

// Fills every 0 of `depth` (CV_32F, equirect) that lies between two valid pixels of its column
// (the disparity direction, where occlusions run): with the farther of the two ends, since an
// occluded pixel is background, or by linear interpolation when the ends nearly agree.
void fillAlongColumns(cv::Mat& depth);

// Fills the zeros left above the first and below the last valid pixel of each column (the
// polar caps) assuming a horizontal plane (ceiling, floor) whose height is taken from the
// nearest valid pixels, smoothed across neighbouring columns and wrapped at the seam.
void fillPolarCaps(cv::Mat& depth);

// Joint bilateral filter of `depth` guided by `guide` (CV_8UC3 or CV_8UC1, same size),
// weighting each neighbour by `weight` (CV_32F >= 0, e.g. confidence) as well; columns wrap
// at the seam. Pixels whose neighbourhood has no weight keep their value.
cv::Mat jointBilateral(const cv::Mat& depth, const cv::Mat& guide, const cv::Mat& weight,
                       int radius, double colourSigma);

}  // namespace rig::depth
