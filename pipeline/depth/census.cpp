// Census transform of a transposed equirect image, with the ±180° seam wrapped.
#include "pipeline/depth/census.h"

#include <algorithm>

namespace rig::depth {

namespace {

template <typename Pixel>
std::vector<uint64_t> censusOf(const cv::Mat& transposedGrey) {
  const int rows = transposedGrey.rows;
  const int cols = transposedGrey.cols;
  constexpr int rx = kCensusWidth / 2;
  constexpr int ry = kCensusHeight / 2;
  std::vector<uint64_t> census(static_cast<size_t>(rows) * cols);
  cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
    const Pixel* neighbourRows[kCensusHeight];
    for (int y = range.start; y < range.end; ++y) {
      for (int k = 0; k < kCensusHeight; ++k) {
        // Rows are longitudes: the seam wraps, so row -1 is the last row.
        const int wrapped = ((y + k - ry) % rows + rows) % rows;
        neighbourRows[k] = transposedGrey.ptr<Pixel>(wrapped);
      }
      const Pixel* centreRow = transposedGrey.ptr<Pixel>(y);
      uint64_t* out = census.data() + static_cast<size_t>(y) * cols;
      for (int x = 0; x < cols; ++x) {
        const Pixel centre = centreRow[x];
        uint64_t bits = 0;
        for (int k = 0; k < kCensusHeight; ++k) {
          for (int i = -rx; i <= rx; ++i) {
            const int xx = std::clamp(x + i, 0, cols - 1);
            bits = (bits << 1) | static_cast<uint64_t>(neighbourRows[k][xx] < centre);
          }
        }
        out[x] = bits;
      }
    }
  });
  return census;
}

}  // namespace

std::vector<uint64_t> censusTransform(const cv::Mat& transposedGrey) {
  CV_Assert(transposedGrey.type() == CV_8U || transposedGrey.type() == CV_16U);
  return transposedGrey.type() == CV_8U ? censusOf<uint8_t>(transposedGrey)
                                        : censusOf<uint16_t>(transposedGrey);
}

}  // namespace rig::depth
