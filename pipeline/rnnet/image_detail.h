// The full-size image's fine detail put back into reflectance the net predicted at a reduced
// size (run_scaled.h).
#pragma once

#include <opencv2/core.hpp>

namespace rig::rnnet {

// reflectance: CV_32FC3 linear, already enlarged to the image's size from a net run at
// runHeight x 2 runHeight (effectiveRunHeight, run_scaled.h: 0 = the net ran at the image's own
// size, and the reflectance is returned unchanged); image: the top image as the net got it
// (CV_32FC3 sRGB in [0, 1], or CV_8UC3).
// Returns reflectance x ((I + e) / (up(I_small) + e))^exponent per channel, the ratio clipped
// to [1/5, 5] and the result to [0, 1], where I is the linear image, I_small its area
// reduction to the net's size and up() the bilinear enlargement the reflectance went through.
// Why: shading varies slowly, so the detail the reduction removed from the image (thin black
// frames, wires, texture) is mostly reflectance; bilinear enlargement leaves a thin dark frame
// at the grey of its surroundings. exponent 0 returns the reflectance unchanged. Measured in
// pipeline/rnnet/README.md ("Image detail").
cv::Mat transferImageDetail(const cv::Mat& reflectance, const cv::Mat& image, int runHeight,
                            double exponent);

}  // namespace rig::rnnet
