// Speckle removal across the panorama's seam (see speckles.h).
#include "pipeline/depth/speckles.h"

#include <algorithm>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace rig::depth {

// OpenCV's filterSpeckles does the labelling; it does not know the image wraps, so it runs on
// a copy widened by maxArea columns of the other side each way (a region reaching past that is
// wider, hence larger, than maxArea anyway) and the middle is kept. Without this a region
// crossing the seam was two halves, each could fall under maxArea, and both were removed.
void removeSpeckles(cv::Mat& disparity, int maxArea) {
  cv::Mat fixedPoint, wrapped;
  disparity.convertTo(fixedPoint, CV_16S, 16.0);
  const int pad = std::min(maxArea, disparity.cols);
  cv::copyMakeBorder(fixedPoint, wrapped, 0, 0, pad, pad, cv::BORDER_WRAP);
  cv::filterSpeckles(wrapped, -16, maxArea, 16);
  disparity.setTo(-1.f, wrapped(cv::Rect(pad, 0, disparity.cols, disparity.rows)) < 0);
}

}  // namespace rig::depth
