// Colourised depth preview for people: a colour-mapped image with a labelled bar in metres.
#include "pipeline/depth/depth_preview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace rig::depth {

namespace {

// Colour-mapped RGB of `values` scaled so that [near, far] spans the map.
cv::Mat colourise(const cv::Mat& values, double near, double far) {
  cv::Mat scaled;
  values.convertTo(scaled, CV_8U, 255.0 / (far - near), -255.0 * near / (far - near));
  cv::Mat bgr, rgb;
  cv::applyColorMap(scaled, bgr, cv::COLORMAP_TURBO);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

}  // namespace

cv::Mat depthPreview(const cv::Mat& depth) {
  CV_Assert(depth.type() == CV_32F && !depth.empty());
  std::vector<float> valid;
  valid.reserve(depth.total());
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (row[u] > 0.f && std::isfinite(row[u])) valid.push_back(row[u]);
    }
  }
  double near = 0.0, far = 1.0;
  if (!valid.empty()) {
    std::sort(valid.begin(), valid.end());
    near = valid[valid.size() * 2 / 100];
    far = valid[valid.size() * 98 / 100];
    if (far - near < 1e-3) far = near + 1e-3;
  }
  cv::Mat clean = depth.clone();
  cv::patchNaNs(clean, 0.0);
  cv::Mat image = colourise(clean, near, far);
  image.setTo(cv::Scalar::all(0), ~(clean > 0.f));

  // The bar: a horizontal ramp over the colour range, with labelled ticks below it.
  const int barHeight = std::max(8, depth.rows / 20);
  const int labelHeight = std::max(14, depth.rows / 16);
  const int margin = depth.cols / 20;
  const int barWidth = depth.cols - 2 * margin;
  cv::Mat ramp(1, barWidth, CV_32F);
  for (int i = 0; i < barWidth; ++i) {
    ramp.at<float>(0, i) = static_cast<float>(near + (far - near) * i / std::max(1, barWidth - 1));
  }
  cv::Mat bar;
  cv::resize(colourise(ramp, near, far), bar, cv::Size(barWidth, barHeight), 0, 0,
             cv::INTER_NEAREST);
  cv::Mat canvas(depth.rows + barHeight + labelHeight + 4, depth.cols, CV_8UC3,
                 cv::Scalar::all(255));
  image.copyTo(canvas(cv::Rect(0, 0, depth.cols, depth.rows)));
  bar.copyTo(canvas(cv::Rect(margin, depth.rows + 2, barWidth, barHeight)));
  const double fontScale = std::max(0.3, depth.rows / 1200.0);
  constexpr int ticks = 5;
  for (int t = 0; t < ticks; ++t) {
    const double metres = near + (far - near) * t / (ticks - 1);
    const int x = margin + (barWidth - 1) * t / (ticks - 1);
    char label[32];
    std::snprintf(label, sizeof label, t == ticks - 1 ? "%.2f m" : "%.2f", metres);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, fontScale, 1, &baseline);
    const int left = std::clamp(x - size.width / 2, 0, depth.cols - size.width);
    cv::line(canvas, {x, depth.rows + 2}, {x, depth.rows + 2 + barHeight}, cv::Scalar::all(0));
    cv::putText(canvas, label, {left, depth.rows + 2 + barHeight + size.height + 2},
                cv::FONT_HERSHEY_SIMPLEX, fontScale, cv::Scalar::all(0), 1, cv::LINE_AA);
  }
  return canvas;
}

}  // namespace rig::depth
