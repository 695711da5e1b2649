// Filling depth holes: occlusions along the disparity direction, the polar caps, edge-aware pass.
#include "pipeline/depth/depth_fill.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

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

void fillOcclusions(cv::Mat& depth, const cv::Mat& disparity, float slack) {
  CV_Assert(depth.type() == CV_32F && disparity.type() == CV_32F &&
            depth.size() == disparity.size());
  const int rows = depth.rows;
  cv::parallel_for_(cv::Range(0, depth.cols), [&](const cv::Range& range) {
    for (int u = range.start; u < range.end; ++u) {
      int lastValid = -1;
      for (int v = 0; v < rows; ++v) {
        const float here = depth.at<float>(v, u);
        if (!(here > 0.f)) continue;
        const int gap = v - lastValid - 1;
        if (lastValid >= 0 && gap > 0) {
          const float jump =
              std::abs(disparity.at<float>(v, u) - disparity.at<float>(lastValid, u));
          if (gap <= jump + slack) {
            const float farther = std::max(depth.at<float>(lastValid, u), here);
            for (int w = lastValid + 1; w < v; ++w) depth.at<float>(w, u) = farther;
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
  const int smoothColumns = std::max(2, cols / 32);
  for (const bool topCap : {true, false}) {
    std::vector<int> edge(cols, -1);
    std::vector<float> height(cols, 0.f);  // plane offset along y, or 0 when unknown
    std::vector<float> edgeDepth(cols, 0.f);
    std::vector<float> samples, depths;
    for (int u = 0; u < cols; ++u) {
      int v = topCap ? 0 : rows - 1;
      const int step = topCap ? 1 : -1;
      while (v >= 0 && v < rows && !(depth.at<float>(v, u) > 0.f)) v += step;
      if (v < 0 || v >= rows) continue;
      edge[u] = v;
      samples.clear();
      depths.clear();
      for (int k = 0; k < sampleRows && v >= 0 && v < rows; ++k, v += step) {
        const float d = depth.at<float>(v, u);
        if (!(d > 0.f)) continue;
        samples.push_back(d * static_cast<float>(std::sin(grid.latitude(v))));
        depths.push_back(d);
      }
      height[u] = median(samples);
      edgeDepth[u] = median(depths);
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
      const int begin = topCap ? 0 : edge[u] + 1;
      const int end = topCap ? edge[u] : rows;
      for (int v = begin; v < end; ++v) {
        const float sine = static_cast<float>(std::sin(grid.latitude(v)));
        // A plane on the far side of the camera (wrong sign) is no ceiling/floor: keep the
        // edge depth. Bound the growth so a nearly level ray cannot run off to a huge depth.
        float d = smoothed[u] / sine;
        if (!(d > 0.f) || !std::isfinite(d)) d = edgeDepth[u];
        depth.at<float>(v, u) = std::clamp(d, 0.5f * edgeDepth[u], 2.f * edgeDepth[u]);
      }
    }
  }
}

void fillSmoothly(cv::Mat& depth) {
  CV_Assert(depth.type() == CV_32F);
  // Level k holds (sum of w / depth, sum of w) averaged over 2^k x 2^k blocks.
  std::vector<cv::Mat> inverse, weight;
  cv::Mat w0 = cv::Mat(depth > 0.f) / 255;
  w0.convertTo(w0, CV_32F);
  cv::Mat i0;
  cv::divide(1.0, depth, i0);
  i0.setTo(0.f, w0 == 0.f);
  inverse.push_back(i0);
  weight.push_back(w0);
  while (inverse.back().rows > 1 && inverse.back().cols > 1) {
    double minWeight;
    cv::minMaxLoc(weight.back(), &minWeight);
    if (minWeight > 0.0) break;
    cv::Mat i, w;
    const cv::Size half((inverse.back().cols + 1) / 2, (inverse.back().rows + 1) / 2);
    cv::resize(inverse.back(), i, half, 0, 0, cv::INTER_AREA);
    cv::resize(weight.back(), w, half, 0, 0, cv::INTER_AREA);
    inverse.push_back(i);
    weight.push_back(w);
  }
  // Normalise each level, then fill each finer level's holes from the coarser one.
  std::vector<cv::Mat> value(inverse.size());
  for (size_t k = 0; k < inverse.size(); ++k) {
    cv::divide(inverse[k], cv::max(weight[k], 1e-12f), value[k]);
  }
  for (size_t k = inverse.size() - 1; k-- > 0;) {
    cv::Mat coarse;
    cv::resize(value[k + 1], coarse, value[k].size(), 0, 0, cv::INTER_LINEAR);
    // Partly covered blocks blend towards the coarse value as their weight falls.
    cv::Mat w = cv::min(weight[k], 1.f);
    value[k] = value[k].mul(w) + coarse.mul(1.f - w);
  }
  cv::Mat filled;
  cv::divide(1.0, value[0], filled);
  for (int v = 0; v < depth.rows; ++v) {
    float* d = depth.ptr<float>(v);
    const float* f = filled.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (!(d[u] > 0.f) && f[u] > 0.f && std::isfinite(f[u])) d[u] = f[u];
    }
  }
}

namespace {

// One 1-D pass of the joint bilateral filter, along rows (wrapping at the seam) or columns
// (clamped at the poles). Also returns each output's total weight, normalised by the spatial
// kernel, as the confidence the second pass gives it.
void bilateralPass(const cv::Mat& depth, const cv::Mat& guide, const cv::Mat& weight,
                   const std::vector<float>& spatial, const std::vector<float>& colour,
                   bool alongRows, cv::Mat& outDepth, cv::Mat& outWeight) {
  const int rows = depth.rows, cols = depth.cols;
  const int radius = static_cast<int>(spatial.size() / 2);
  float spatialSum = 0;
  for (float s : spatial) spatialSum += s;
  outDepth = depth.clone();
  outWeight = cv::Mat::zeros(depth.size(), CV_32F);
  cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      const uint8_t* centreGuide = guide.ptr<uint8_t>(v);
      for (int u = 0; u < cols; ++u) {
        float sum = 0, total = 0;
        for (int k = -radius; k <= radius; ++k) {
          int vv = v, uu = u;
          if (alongRows) {
            uu += k;
            uu = uu < 0 ? uu + cols : (uu >= cols ? uu - cols : uu);
          } else {
            vv += k;
            if (vv < 0 || vv >= rows) continue;
          }
          const float d = depth.at<float>(vv, uu);
          const float w = weight.at<float>(vv, uu);
          if (!(d > 0.f) || !(w > 0.f)) continue;
          const int difference = std::abs(guide.at<uint8_t>(vv, uu) - centreGuide[u]);
          const float kernel = spatial[k + radius] * colour[difference] * w;
          sum += kernel * d;
          total += kernel;
        }
        if (total > 1e-20f) {
          outDepth.at<float>(v, u) = sum / total;
          outWeight.at<float>(v, u) = total / spatialSum;
        }
      }
    }
  });
}

}  // namespace

cv::Mat jointBilateral(const cv::Mat& depth, const cv::Mat& guide, const cv::Mat& weight,
                       int radius, double colourSigma) {
  CV_Assert(depth.type() == CV_32F && weight.type() == CV_32F && depth.size() == guide.size() &&
            depth.size() == weight.size() && guide.depth() == CV_8U && radius >= 1);
  // Separable (rows, then columns): 2(2r + 1) taps instead of (2r + 1)^2, on grey levels.
  cv::Mat grey = guide;
  if (guide.channels() == 3) cv::cvtColor(guide, grey, cv::COLOR_RGB2GRAY);
  CV_Assert(grey.type() == CV_8U);
  const double spatialSigma = std::max(1.0, radius / 2.0);
  std::vector<float> spatial(2 * radius + 1);
  for (int k = -radius; k <= radius; ++k) {
    spatial[k + radius] = static_cast<float>(std::exp(-k * k / (2 * spatialSigma * spatialSigma)));
  }
  std::vector<float> colour(256);
  for (int i = 0; i < 256; ++i) {
    colour[i] = static_cast<float>(std::exp(-i * i / (2 * colourSigma * colourSigma)));
  }
  cv::Mat across, acrossWeight, out, outWeight;
  bilateralPass(depth, grey, weight, spatial, colour, true, across, acrossWeight);
  bilateralPass(across, grey, acrossWeight, spatial, colour, false, out, outWeight);
  return out;
}

}  // namespace rig::depth
