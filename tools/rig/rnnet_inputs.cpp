// Loading a top image + depth as the network input.
#include "tools/rig/rnnet_inputs.h"

#include <algorithm>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"

namespace rig::cli {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

RnnetInputs loadRnnetInputs(const std::string& topPath, const std::string& depthPath) {
  RnnetInputs in;
  if (endsWith(topPath, ".exr")) {
    const cv::Mat linear = readExr(topPath);
    if (linear.type() != CV_32FC3) throw Error(topPath + ": the top image must have 3 channels");
    in.srgb.create(linear.size(), CV_32FC3);
    for (int y = 0; y < linear.rows; ++y)
      for (int x = 0; x < linear.cols; ++x)
        for (int c = 0; c < 3; ++c)
          in.srgb.at<cv::Vec3f>(y, x)[c] =
              linearToSrgb(std::clamp(linear.at<cv::Vec3f>(y, x)[c], 0.f, 1.f));
  } else {
    readPng(topPath).convertTo(in.srgb, CV_32FC3, 1.0 / 255.0);
  }
  in.depth = readExr(depthPath);
  if (in.depth.type() != CV_32FC1) throw Error(depthPath + ": depth must have one channel");
  if (in.depth.size() != in.srgb.size())
    throw Error(depthPath + ": depth is " + std::to_string(in.depth.cols) + "x" +
                std::to_string(in.depth.rows) + " but " + topPath + " is " +
                std::to_string(in.srgb.cols) + "x" + std::to_string(in.srgb.rows));
  return in;
}

}  // namespace rig::cli
