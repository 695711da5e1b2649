// Manhattan snapping of noisy normals (see manhattan.h).
#include "pipeline/normals/manhattan.h"

#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/short_number.h"
#include "pipeline/normals/guided_filter.h"

namespace rig::normals {

namespace {

constexpr double kPi = 3.14159265358979323846;

void requireNormals(const cv::Mat& normals) {
  if (normals.empty() || normals.type() != CV_32FC3) {
    throw Error("Manhattan normals: the normal map must be CV_32FC3");
  }
}

int scaledWindow(int window, int rows) {
  const int scaled = static_cast<int>(std::lround(window * rows / 512.0));
  return std::max(1, scaled | 1);
}

}  // namespace

double dominantYawDegrees(const cv::Mat& normals) {
  requireNormals(normals);
  // Azimuths times 4 fold the four wall directions onto one; 2-degree bins (0.5 degree of yaw).
  constexpr int kBins = 180;
  std::vector<double> histogram(kBins, 0.0);
  // Weighted sums of the folded angles' unit vectors per bin, for the sub-bin estimate.
  std::vector<double> sumCos(kBins, 0.0), sumSin(kBins, 0.0);
  double total = 0;
  for (int v = 0; v < normals.rows; ++v) {
    const auto* row = normals.ptr<cv::Vec3f>(v);
    for (int u = 0; u < normals.cols; ++u) {
      const cv::Vec3f& n = row[u];
      if (!std::isfinite(n[0]) || !std::isfinite(n[1]) || !std::isfinite(n[2])) continue;
      const double vertical = std::abs(n[1]);
      if (vertical >= 0.5 || n[0] * n[0] + n[2] * n[2] < 1e-6) continue;
      double folded = std::fmod(4.0 * std::atan2(n[2], n[0]), 2 * kPi);
      if (folded < 0) folded += 2 * kPi;
      const int bin = std::min(kBins - 1, static_cast<int>(folded / (2 * kPi) * kBins));
      const double weight = 1.0 - vertical;
      histogram[bin] += weight;
      sumCos[bin] += weight * std::cos(folded);
      sumSin[bin] += weight * std::sin(folded);
      total += weight;
    }
  }
  if (total <= 0) throw Error("Manhattan normals: no near-horizontal normal to find walls from");
  // Circular smoothing over +-45 degrees folded (+-11 of yaw) so one noisy bin does not win.
  constexpr int kHalfWindow = 22;
  int best = 0;
  double bestScore = -1;
  for (int bin = 0; bin < kBins; ++bin) {
    double score = 0;
    for (int k = -kHalfWindow; k <= kHalfWindow; ++k) score += histogram[(bin + k + kBins) % kBins];
    if (score > bestScore) {
      bestScore = score;
      best = bin;
    }
  }
  // The circular mean of the angles in the winning window: a sharp peak anywhere inside the
  // window gives the same window score, so the window's position alone would be biased.
  double c = 0, s = 0;
  for (int k = -kHalfWindow; k <= kHalfWindow; ++k) {
    c += sumCos[(best + k + kBins) % kBins];
    s += sumSin[(best + k + kBins) % kBins];
  }
  double folded = std::atan2(s, c);
  if (folded < 0) folded += 2 * kPi;
  return std::fmod(folded / 4.0 * 180.0 / kPi, 90.0);
}

ManhattanResult snapToManhattan(const cv::Mat& normals, const cv::Mat& image,
                                const ManhattanOptions& options) {
  requireNormals(normals);
  requireEquirect(normals, "normal map");
  if (image.type() != CV_8UC3 || image.size() != normals.size()) {
    throw Error("Manhattan normals: the image must be 8-bit RGB of the normal map's size");
  }
  if (!(options.thresholdDegrees > 0 && options.thresholdDegrees < 90)) {
    throw Error("Manhattan normals: threshold " + shortNumber(options.thresholdDegrees) +
                " degrees must be in (0, 90)");
  }
  ManhattanResult result;
  result.yawDegrees = dominantYawDegrees(normals);
  const double yaw = result.yawDegrees * kPi / 180.0;
  const std::array<cv::Vec3f, 3> axes = {
      cv::Vec3f(0.f, 1.f, 0.f),
      cv::Vec3f(static_cast<float>(std::cos(yaw)), 0.f, static_cast<float>(std::sin(yaw))),
      cv::Vec3f(static_cast<float>(-std::sin(yaw)), 0.f, static_cast<float>(std::cos(yaw)))};
  const float cosThreshold = static_cast<float>(std::cos(options.thresholdDegrees * kPi / 180.0));

  // One-hot votes: axis 0-2 or "other" (channel 3); unknown normals do not vote.
  cv::Mat votes(normals.size(), CV_32FC4, cv::Scalar::all(0));
  normals.forEach<cv::Vec3f>([&](const cv::Vec3f& n, const int* at) {
    if (n.dot(n) < 0.25f) return;
    int best = 3;
    float bestCos = cosThreshold;
    for (int a = 0; a < 3; ++a) {
      const float c = std::abs(n.dot(axes[a]));
      if (c > bestCos) {
        bestCos = c;
        best = a;
      }
    }
    votes.at<cv::Vec4f>(at[0], at[1])[best] = 1.f;
  });
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_RGB2GRAY);
  grey.convertTo(grey, CV_32F, 1.0 / 255.0);
  const int subsample =
      normals.rows % options.subsample == 0 && normals.cols % options.subsample == 0
          ? options.subsample
          : 1;
  const cv::Mat smoothed =
      guidedFilter(grey, votes, scaledWindow(options.window, normals.rows), options.eps, subsample);

  // Only the sign of direction . axis is needed: per-row and per-column factors of the
  // direction (cos(lat) sin(lon), sin(lat), cos(lat) cos(lon)), not one trig call per pixel.
  const Equirect grid = Equirect::of(normals);
  std::vector<float> sinLon(normals.cols), cosLon(normals.cols);
  for (int u = 0; u < normals.cols; ++u) {
    const Eigen::Vector3d d = grid.direction(u, grid.height / 2.0 - 0.5);
    const double horizontal = std::hypot(d.x(), d.z());
    sinLon[u] = static_cast<float>(d.x() / horizontal);
    cosLon[u] = static_cast<float>(d.z() / horizontal);
  }
  result.normal = normals.clone();
  std::vector<int> snappedRows(normals.rows, 0);
  for (int v = 0; v < normals.rows; ++v) {
    const auto* score = smoothed.ptr<cv::Vec4f>(v);
    auto* out = result.normal.ptr<cv::Vec3f>(v);
    const Eigen::Vector3d rowDirection = grid.direction(0, v);
    const float sinLat = static_cast<float>(rowDirection.y());
    const float cosLat = static_cast<float>(std::sqrt(std::max(0.0, 1.0 - sinLat * sinLat)));
    for (int u = 0; u < normals.cols; ++u) {
      int best = 3;
      for (int a = 0; a < 3; ++a) {
        if (score[u][a] > score[u][best]) best = a;
      }
      if (best == 3 || score[u][best] <= 0.f) continue;
      const cv::Vec3f& axis = axes[best];
      const float facing = cosLat * (sinLon[u] * axis[0] + cosLon[u] * axis[2]) + sinLat * axis[1];
      out[u] = facing > 0.f ? -axis : axis;
      ++snappedRows[v];
    }
  }
  double snapped = 0;
  for (int count : snappedRows) snapped += count;
  result.snappedShare = snapped / static_cast<double>(normals.total());
  return result;
}

}  // namespace rig::normals
