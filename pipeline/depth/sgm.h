// Semi-global matching of a transposed top/bottom equirect pair (disparity along image rows).
#pragma once

#include <opencv2/core.hpp>

namespace rig::depth {

// In the transposed frame a row is one longitude (original column) and x is the original row,
// so a point at x in the top image is at x - d in the bottom image: the usual left/right
// layout with top = left. Rows wrap around (the ±180° seam); x is bounded by the poles.
struct SgmParams {
  int disparities = 64;      // searched d = 0 .. disparities-1
  int penaltySmall = 12;     // P1: disparity change of one
  int penaltyLarge = 200;    // P2: larger jumps, lowered across intensity edges
  int edgeIntensity = 12;    // |dI| at which P2 is halved (edge-aware P2)
  int paths = 8;             // 4 (axis-aligned) or 8 (plus diagonals)
  int seamWarmup = 64;       // steps a wrapped path runs before it starts counting
  double uniqueness = 0.03;  // best cost must beat the runner-up by this fraction
  double consistency = 1.0;  // max |d_top - d_bottom| in pixels for a consistent match
};

struct SgmResult {
  cv::Mat disparity;   // CV_32F, sub-pixel top disparity, -1 where rejected
  cv::Mat margin;      // CV_32F, (second best - best) / best aggregated cost, >= 0
  cv::Mat consistent;  // CV_8U, 255 where the match passed uniqueness and top-bottom checks
};

// topT, bottomT: grey transposed images of one size, CV_8U or CV_16U (a smoothed image keeps
// its fractional levels in 16 bits, so census comparisons in dark flat areas are not ties).
// guideT: CV_8U grey top image (transposed) whose edges lower P2. Throws cv::Exception on
// misuse (the public entry point validates user input first).
SgmResult semiGlobalMatch(const cv::Mat& topT, const cv::Mat& bottomT, const cv::Mat& guideT,
                          const SgmParams& params);

}  // namespace rig::depth
