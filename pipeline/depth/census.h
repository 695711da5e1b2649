// Census transform of a transposed equirect image, with the ±180° seam wrapped.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace rig::depth {

// Census window: kCensusWidth along the disparity direction (x of the transposed image) by
// kCensusHeight across it; 7 x 7 = 49 comparisons fit one 64-bit word. Measured on lrg360,
// 7 x 7 beat 9 x 7 (bedroom AbsRel 0.074 against 0.080), 5 x 5 and 11 x 5.
constexpr int kCensusWidth = 7;
constexpr int kCensusHeight = 7;
constexpr int kMaxCensusCost = kCensusWidth * kCensusHeight;

// One 64-bit census word per pixel of `transposedGrey` (CV_8U or CV_16U, rows = longitude, so its
// first and last rows are neighbours across the seam), row-major. Bit k is set when neighbour k is
// darker than the centre. Rows wrap around; columns (towards the poles) are clamped.
std::vector<uint64_t> censusTransform(const cv::Mat& transposedGrey);

}  // namespace rig::depth
