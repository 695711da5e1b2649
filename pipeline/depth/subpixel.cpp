// Sub-pixel disparity refinement by Gauss-Newton intensity alignment of small windows.
#include "pipeline/depth/subpixel.h"

#include <algorithm>
#include <cmath>

namespace rig::depth {

namespace {

// Linear interpolation along x (the disparity direction) of one row; x is clamped inside.
inline float sampleRow(const float* row, int cols, float x) {
  x = std::clamp(x, 0.f, static_cast<float>(cols - 1));
  const int x0 = std::min(static_cast<int>(x), cols - 2);
  const float t = x - x0;
  return row[x0] + t * (row[x0 + 1] - row[x0]);
}

}  // namespace

void refineSubpixel(const cv::Mat& topT, const cv::Mat& bottomT, cv::Mat& disparityT, int radius,
                    int iterations) {
  CV_Assert(topT.type() == CV_32F && bottomT.type() == CV_32F && disparityT.type() == CV_32F &&
            topT.size() == bottomT.size() && topT.size() == disparityT.size() && topT.cols >= 2);
  const int rows = topT.rows, cols = topT.cols;
  cv::Mat gradient(bottomT.size(), CV_32F);
  for (int y = 0; y < rows; ++y) {
    const float* b = bottomT.ptr<float>(y);
    float* g = gradient.ptr<float>(y);
    g[0] = b[1] - b[0];
    g[cols - 1] = b[cols - 1] - b[cols - 2];
    for (int x = 1; x < cols - 1; ++x) g[x] = 0.5f * (b[x + 1] - b[x - 1]);
  }
  // Below this mean squared gradient (in 16-bit grey units) the window is too flat to align.
  const double minGradient = 0.25 * 256.0 * 256.0 * (2 * radius + 1) * (2 * radius + 1);
  const cv::Mat initial = disparityT.clone();
  cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      const float* start = initial.ptr<float>(y);
      float* out = disparityT.ptr<float>(y);
      for (int x = radius; x < cols - radius; ++x) {
        if (!(start[x] > 0.f)) continue;
        float d = start[x];
        for (int iteration = 0; iteration < iterations; ++iteration) {
          double eg = 0, gg = 0;
          for (int dy = -radius; dy <= radius; ++dy) {
            const int yy = ((y + dy) % rows + rows) % rows;
            const float* t = topT.ptr<float>(yy);
            const float* b = bottomT.ptr<float>(yy);
            const float* g = gradient.ptr<float>(yy);
            for (int dx = -radius; dx <= radius; ++dx) {
              const float xb = static_cast<float>(x + dx) - d;
              const float error = t[x + dx] - sampleRow(b, cols, xb);
              const float slope = sampleRow(g, cols, xb);
              eg += error * slope;
              gg += slope * slope;
            }
          }
          if (gg < minGradient) break;
          // e + delta * g -> 0 in the least-squares sense, with B sampled at x - d - delta.
          d = std::clamp(static_cast<float>(d - eg / gg), start[x] - 1.f, start[x] + 1.f);
        }
        out[x] = std::max(d, 1e-3f);
      }
    }
  });
}

}  // namespace rig::depth
