// Where a reflectance sMSE comes from: its per-pixel error summed over the ground truth's
// surfaces (black paint, floor, ceiling, walls, the rest), for finding what a model gets wrong.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace rig::eval {

struct SurfaceError {
  std::string surface;        // "black", "floor", "ceiling", "wall" or "other"
  double share = 0;           // of the image's pixels
  double truthMean = 0;       // mean sRGB value of the ground truth there (all channels)
  double predictionMean = 0;  // of the prediction after the sMSE's one scale
  double contribution = 0;    // its part of the full-image sMSE: the parts add up to it
};

// pred, gt: as reflectanceSmse (sRGB codes or [0, 1] floats, one size); gtNormals: the true
// normals, CV_32FC3 camera frame (y down), (0,0,0) = none. The surfaces are disjoint: "black"
// where the truth's mean channel is below 0.1 (lrg360's black furniture is about 0.014), then
// by the true normal: "floor" facing up and "ceiling" down within 26 degrees (|n_y| > 0.9),
// "wall" within 12 degrees of horizontal (|n_y| < 0.2), "other" for the rest and for pixels
// without a normal. All five are listed, empty ones with share 0. Full image (one scale over
// every pixel, as reflectanceSmse with Region::Full). Throws rig::Error on mismatched sizes.
std::vector<SurfaceError> reflectanceErrorBySurface(const cv::Mat& pred, const cv::Mat& gt,
                                                    const cv::Mat& gtNormals);

}  // namespace rig::eval
