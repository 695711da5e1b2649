// The preview.png contact sheet of a processed capture.
#include "pipeline/process/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/color.h"

namespace rig::process {

cv::Mat hdrPreview(const cv::Mat& linear) {
  CV_Assert(linear.type() == CV_32FC3);
  std::vector<float> luminance;
  luminance.reserve(linear.total());
  for (int v = 0; v < linear.rows; ++v) {
    const auto* row = linear.ptr<cv::Vec3f>(v);
    for (int u = 0; u < linear.cols; ++u) {
      const float y = 0.2126f * row[u][0] + 0.7152f * row[u][1] + 0.0722f * row[u][2];
      if (std::isfinite(y)) luminance.push_back(y);
    }
  }
  float top = 1.f;
  if (!luminance.empty()) {
    const size_t k = luminance.size() * 99 / 100;
    std::nth_element(luminance.begin(), luminance.begin() + k, luminance.end());
    if (luminance[k] > 0.f) top = luminance[k];
  }
  return linearToSrgb8(linear, 1.f / top);
}

cv::Mat contactSheet(const std::vector<Tile>& tiles, int columns, int tileWidth) {
  const int labelHeight = 28;
  const int tileHeight = tileWidth / 2;
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  cv::Mat sheet(rows * (tileHeight + labelHeight), columns * tileWidth, CV_8UC3,
                cv::Scalar(32, 32, 32));
  for (size_t i = 0; i < tiles.size(); ++i) {
    const int x = static_cast<int>(i % columns) * tileWidth;
    const int y = static_cast<int>(i / columns) * (tileHeight + labelHeight);
    cv::putText(sheet, tiles[i].label, cv::Point(x + 6, y + 20), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
    const cv::Mat& image = tiles[i].image;
    if (image.empty()) continue;
    const double scale = std::min(static_cast<double>(tileWidth) / image.cols,
                                  static_cast<double>(tileHeight) / image.rows);
    cv::Mat scaled;
    cv::resize(image, scaled, cv::Size(), scale, scale, cv::INTER_AREA);
    scaled.copyTo(sheet(cv::Rect(x, y + labelHeight, scaled.cols, scaled.rows)));
  }
  return sheet;
}

}  // namespace rig::process
