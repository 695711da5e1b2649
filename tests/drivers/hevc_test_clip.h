// Encodes a short HEVC clip at test time (libavcodec + libx265), for the Gear 360 tests.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace rig::drivers::testing {

// The picture of frame k (RGB), so tests can compare what was decoded with what was encoded.
cv::Mat testPicture(int k, int width, int height);

// One HEVC access unit per frame (headers in the first), or empty when no HEVC encoder is
// available (then the tests skip).
std::vector<std::vector<uint8_t>> encodeHevcClip(int frames, int width, int height);

}  // namespace rig::drivers::testing
