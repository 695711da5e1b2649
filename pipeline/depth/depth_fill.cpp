// Filling depth holes: occlusions along the disparity direction, the polar caps, edge-aware pass.
#include "pipeline/depth/depth_fill.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pipeline/core/equirect.h"

namespace rig::depth {

namespace {

// Ends closer than this ratio are one surface (interpolate); farther apart, an occlusion.
constexpr float kSameSurfaceRatio = 1.1f;

float median(std::vector<float>& values) {
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

void fillAlongColumns(cv::Mat& depth) {
  CV_Assert(depth.type() == CV_32F);
  const int rows = depth.rows;
  cv::parallel_for_(cv::Range(0, depth.cols), [&](const cv::Range& range) {
    for (int u = range.start; u < range.end; ++u) {
      int lastValid = -1;
      for (int v = 0; v < rows; ++v) {
        const float here = depth.at<float>(v, u);
        if (!(here > 0.f)) continue;
        if (lastValid >= 0 && v - lastValid > 1) {
          const float above = depth.at<float>(lastValid, u);
          const bool sameSurface =
              std::max(above, here) < kSameSurfaceRatio * std::min(above, here);
          const float farther = std::max(above, here);
          for (int w = lastValid + 1; w < v; ++w) {
            const float t = static_cast<float>(w - lastValid) / (v - lastValid);
            depth.at<float>(w, u) = sameSurface ? above + t * (here - above) : farther;
          }
        }
        lastValid = v;
      }
    }
  });
}

void fillPolarCaps(cv::Mat& depth) {
  CV_Assert(depth.type() == CV_32F);
  const Equirect grid = Equirect::of(depth);
  const int rows = depth.rows, cols = depth.cols;
  // Rows of the plane estimate: the first valid pixels of the column, this many rows deep.
  const int sampleRows = std::max(2, rows / 32);
  const int smoothColumns = std::max(2, cols / 64);
  for (const bool topCap : {true, false}) {
    std::vector<int> edge(cols, -1);
    std::vector<float> height(cols, 0.f);  // plane offset along y, or 0 when unknown
    std::vector<float> samples;
    for (int u = 0; u < cols; ++u) {
      int v = topCap ? 0 : rows - 1;
      const int step = topCap ? 1 : -1;
      while (v >= 0 && v < rows && !(depth.at<float>(v, u) > 0.f)) v += step;
      if (v < 0 || v >= rows) continue;
      edge[u] = v;
      samples.clear();
      for (int k = 0; k < sampleRows && v >= 0 && v < rows; ++k, v += step) {
        const float d = depth.at<float>(v, u);
        if (d > 0.f) samples.push_back(d * static_cast<float>(std::sin(grid.latitude(v))));
      }
      height[u] = median(samples);
    }
    // Smooth the plane height over neighbouring columns (wrapping at the seam) so one bad
    // column does not become a spike towards the pole.
    std::vector<float> smoothed(cols, 0.f);
    for (int u = 0; u < cols; ++u) {
      samples.clear();
      for (int k = -smoothColumns; k <= smoothColumns; ++k) {
        const int w = ((u + k) % cols + cols) % cols;
        if (edge[w] >= 0) samples.push_back(height[w]);
      }
      if (!samples.empty()) smoothed[u] = median(samples);
    }
    for (int u = 0; u < cols; ++u) {
      if (edge[u] < 0) continue;
      const float edgeDepth = depth.at<float>(edge[u], u);
      const int begin = topCap ? 0 : edge[u] + 1;
      const int end = topCap ? edge[u] : rows;
      for (int v = begin; v < end; ++v) {
        const float sine = static_cast<float>(std::sin(grid.latitude(v)));
        // A plane on the far side of the camera (wrong sign) is no ceiling/floor: keep the
        // edge depth. Bound the growth so a nearly level ray cannot run off to a huge depth.
        float d = smoothed[u] / sine;
        if (!(d > 0.f) || !std::isfinite(d)) d = edgeDepth;
        depth.at<float>(v, u) = std::clamp(d, 0.5f * edgeDepth, 2.f * edgeDepth);
      }
    }
  }
  // Columns with no valid pixel at all take the nearest filled column along each row.
  for (int v = 0; v < rows; ++v) {
    float* row = depth.ptr<float>(v);
    int seed = -1;
    for (int u = 0; u < cols; ++u) {
      if (row[u] > 0.f) seed = u;
    }
    if (seed < 0) continue;
    float last = row[seed];
    for (int k = 1; k <= cols; ++k) {
      const int u = (seed + k) % cols;
      if (row[u] > 0.f) {
        last = row[u];
      } else {
        row[u] = last;
      }
    }
  }
}

cv::Mat jointBilateral(const cv::Mat& depth, const cv::Mat& guide, const cv::Mat& weight,
                       int radius, double colourSigma) {
  CV_Assert(depth.type() == CV_32F && weight.type() == CV_32F && depth.size() == guide.size() &&
            depth.size() == weight.size() && guide.depth() == CV_8U);
  const int rows = depth.rows, cols = depth.cols;
  const int channels = guide.channels();
  // Every other neighbour: twice the reach for the same work.
  const int stride = radius >= 4 ? 2 : 1;
  const double spatialSigma = std::max(1.0, radius / 2.0);
  std::vector<float> spatial((2 * radius + 1) * (2 * radius + 1));
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      spatial[(dy + radius) * (2 * radius + 1) + dx + radius] =
          static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2 * spatialSigma * spatialSigma)));
    }
  }
  std::vector<float> colour(255 * 3 + 1);
  for (size_t i = 0; i < colour.size(); ++i) {
    const double difference = static_cast<double>(i) / channels;
    colour[i] =
        static_cast<float>(std::exp(-difference * difference / (2 * colourSigma * colourSigma)));
  }
  cv::Mat out = depth.clone();
  cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      const uint8_t* centreGuide = guide.ptr<uint8_t>(v);
      for (int u = 0; u < cols; ++u) {
        double sum = 0, total = 0;
        for (int dy = -radius; dy <= radius; dy += stride) {
          const int vv = v + dy;
          if (vv < 0 || vv >= rows) continue;
          const float* d = depth.ptr<float>(vv);
          const float* w = weight.ptr<float>(vv);
          const uint8_t* g = guide.ptr<uint8_t>(vv);
          for (int dx = -radius; dx <= radius; dx += stride) {
            int uu = u + dx;
            uu = uu < 0 ? uu + cols : (uu >= cols ? uu - cols : uu);
            if (!(d[uu] > 0.f) || !(w[uu] > 0.f)) continue;
            int difference = 0;
            for (int c = 0; c < channels; ++c) {
              difference += std::abs(g[uu * channels + c] - centreGuide[u * channels + c]);
            }
            const double k = spatial[(dy + radius) * (2 * radius + 1) + dx + radius] *
                             colour[difference] * w[uu];
            sum += k * d[uu];
            total += k;
          }
        }
        if (total > 1e-12) out.at<float>(v, u) = static_cast<float>(sum / total);
      }
    }
  });
  return out;
}

}  // namespace rig::depth
