// Filling depth holes: occlusions along the disparity direction, the polar caps, edge-aware pass.
#pragma once

#include <opencv2/core.hpp>

namespace rig::depth {

// Fills the occlusions of `depth` (CV_32F, equirect, 0 = hole): a run of holes along a column
// (the disparity direction) between two valid pixels whose row disparities (`disparity`,
// CV_32F) differ by at least the run's length, less `slack`, is the background hidden from the
// bottom camera by the foreground, so it takes the farther end's depth. Other holes are left.
void fillOcclusions(cv::Mat& depth, const cv::Mat& disparity, float slack);

// Fills the zeros left above the first and below the last valid pixel of each column (the
// polar caps) assuming a horizontal plane (ceiling, floor) whose height is taken from the
// nearest valid pixels, smoothed across neighbouring columns and wrapped at the seam.
void fillPolarCaps(cv::Mat& depth);

// Fills every remaining hole from its surroundings by push-pull: inverse depth averaged over
// ever coarser levels until each hole is covered, then interpolated back down. Smooth, not
// edge-aware (jointBilateral() restores the edges). Holes stay only if nothing is valid.
void fillSmoothly(cv::Mat& depth);

// Joint bilateral filter of `depth` guided by the grey levels of `guide` (CV_8UC3 RGB or
// CV_8UC1, same size), weighting each neighbour by `weight` (CV_32F >= 0, e.g. confidence) as
// well; separable (a pass along rows, wrapping at the seam, then along columns), radius >= 1.
// Pixels whose neighbourhood has no weight keep their value.
cv::Mat jointBilateral(const cv::Mat& depth, const cv::Mat& guide, const cv::Mat& weight,
                       int radius, double colourSigma);

}  // namespace rig::depth
