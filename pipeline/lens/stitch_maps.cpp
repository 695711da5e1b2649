// Building the dual-fisheye stitching tables and applying them.
#include "pipeline/lens/stitch_maps.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/error.h"

namespace rig::lens {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Angle (radians) between a direction and the lens rim, positive inside the field of view.
double rimMargin(const FisheyeLens& lens, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d d = lens.rotation.transpose() * direction;
  const double theta = std::acos(std::clamp(d.z(), -1.0, 1.0));
  return lens.fovDegrees * kPi / 360.0 - theta;
}
}  // namespace

StitchMaps buildStitchMaps(const FisheyeLens& front, const FisheyeLens& rear, int frameWidth,
                           int frameHeight, const Equirect& output,
                           const Eigen::Matrix3d& rectification) {
  if (frameWidth <= 0 || frameHeight <= 0 || output.width <= 0 || output.height <= 0)
    throw Error("stitch maps: frame and output sizes must be positive");
  StitchMaps maps;
  maps.frameWidth = frameWidth;
  maps.frameHeight = frameHeight;
  const cv::Size size(output.width, output.height);
  maps.frontX.create(size, CV_32FC1);
  maps.frontY.create(size, CV_32FC1);
  maps.rearX.create(size, CV_32FC1);
  maps.rearY.create(size, CV_32FC1);
  maps.frontWeight.create(size, CV_32FC1);
  maps.covered.create(size, CV_8UC1);
  for (int v = 0; v < output.height; ++v) {
    for (int u = 0; u < output.width; ++u) {
      const Eigen::Vector3d camera = rectification.transpose() * output.direction(u, v);
      const auto frontPixel = front.project(camera);
      const auto rearPixel = rear.project(camera);
      maps.frontX.at<float>(v, u) = frontPixel ? static_cast<float>(frontPixel->x()) : -1.f;
      maps.frontY.at<float>(v, u) = frontPixel ? static_cast<float>(frontPixel->y()) : -1.f;
      maps.rearX.at<float>(v, u) = rearPixel ? static_cast<float>(rearPixel->x()) : -1.f;
      maps.rearY.at<float>(v, u) = rearPixel ? static_cast<float>(rearPixel->y()) : -1.f;
      double weight = 0.0;
      if (frontPixel && rearPixel) {
        const double a = std::max(rimMargin(front, camera), 0.0);
        const double b = std::max(rimMargin(rear, camera), 0.0);
        weight = a + b > 0.0 ? a / (a + b) : 0.5;
      } else if (frontPixel) {
        weight = 1.0;
      }
      maps.frontWeight.at<float>(v, u) = static_cast<float>(weight);
      maps.covered.at<uint8_t>(v, u) = (frontPixel || rearPixel) ? 255 : 0;
    }
  }
  return maps;
}

cv::Mat stitch(const StitchMaps& maps, const cv::Mat& frame) {
  if (frame.cols != maps.frameWidth || frame.rows != maps.frameHeight)
    throw Error("stitch: frame is " + std::to_string(frame.cols) + "x" +
                std::to_string(frame.rows) + ", the calibration is for " +
                std::to_string(maps.frameWidth) + "x" + std::to_string(maps.frameHeight));
  if (frame.channels() != 1 && frame.channels() != 3)
    throw Error("stitch: frame must have 1 or 3 channels");
  cv::Mat source;
  frame.convertTo(source, CV_MAKETYPE(CV_32F, frame.channels()));
  cv::Mat frontSample, rearSample;
  cv::remap(source, frontSample, maps.frontX, maps.frontY, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(source, rearSample, maps.rearX, maps.rearY, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::Mat frontWeight = maps.frontWeight, rearWeight = 1.0 - maps.frontWeight;
  if (frame.channels() == 3) {
    cv::merge(std::vector<cv::Mat>(3, maps.frontWeight), frontWeight);
    cv::merge(std::vector<cv::Mat>(3, cv::Mat(rearWeight)), rearWeight);
  }
  cv::Mat blended = frontSample.mul(frontWeight) + rearSample.mul(rearWeight);
  blended.setTo(cv::Scalar::all(0), maps.covered == 0);
  cv::Mat result;
  blended.convertTo(result, frame.type());
  return result;
}

}  // namespace rig::lens
