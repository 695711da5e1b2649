// Colourised depth preview for people: a colour-mapped image with a labelled bar in metres.
#pragma once

#include <opencv2/core.hpp>

namespace rig::depth {

// depth: CV_32F metres, 0 = none (shown black). The colour range spans the 2nd to 98th
// percentile of the valid depth; a bar with tick labels in metres is appended below the image.
// Returns CV_8UC3 RGB.
cv::Mat depthPreview(const cv::Mat& depth);

}  // namespace rig::depth
