// The preview.png contact sheet of a processed capture: every result as a labelled tile.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace rig::process {

struct Tile {
  std::string label;
  cv::Mat image;  // CV_8UC3 RGB, any size (scaled to the tile size, aspect kept)
};

// Lays the tiles out `columns` wide, each tileWidth pixels wide with its label above it.
// Returns CV_8UC3 RGB.
cv::Mat contactSheet(const std::vector<Tile>& tiles, int columns = 3, int tileWidth = 512);

// Linear HDR -> 8-bit sRGB preview, exposed so that the 99th percentile of luminance maps to 1.
cv::Mat hdrPreview(const cv::Mat& linear);

}  // namespace rig::process
