// Dense depth from a rectified top/bottom equirect pair: our SGM matcher or OpenCV's StereoSGBM.
#include "pipeline/depth/depth_estimation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/stereo_geometry.h"
#include "pipeline/depth/depth_fill.h"
#include "pipeline/depth/sgbm_baseline.h"
#include "pipeline/depth/speckles.h"
#include "pipeline/depth/subpixel.h"

namespace rig::depth {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Margin (second best / best - 1) of the aggregated cost at which confidence saturates.
constexpr float kConfidentMargin = 0.3f;
// Confidence given to a filled pixel: it is a guess from its surroundings.
constexpr float kFilledConfidence = 0.05f;

void validate(const cv::Mat& top, const cv::Mat& bottom, double baseline,
              const DepthOptions& options) {
  requireEquirect(top, "top image");
  requireEquirect(bottom, "bottom image");
  if (top.size() != bottom.size()) {
    throw Error("bottom image is " + std::to_string(bottom.cols) + "x" +
                std::to_string(bottom.rows) + " but the top image is " + std::to_string(top.cols) +
                "x" + std::to_string(top.rows));
  }
  for (const cv::Mat* image : {&top, &bottom}) {
    if (image->type() != CV_8UC3 && image->type() != CV_8UC1) {
      throw Error(std::string(image == &top ? "top" : "bottom") +
                  " image: expected 8-bit grey or RGB");
    }
  }
  if (!(baseline > 0.0) || !std::isfinite(baseline)) {
    throw Error("baseline must be a finite positive number of metres, got " +
                std::to_string(baseline));
  }
  if (!(options.minDepth > 0.0) || !std::isfinite(options.minDepth)) {
    throw Error("minimum depth must be a finite positive number of metres, got " +
                std::to_string(options.minDepth));
  }
}

cv::Mat toGrey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

// Gaussian blur that wraps across the ±180° seam instead of reflecting at it, into 16 bits
// (256 steps per 8-bit level) so the fractional levels it creates survive.
cv::Mat blurWrapped(const cv::Mat& image, double sigma) {
  cv::Mat wide;
  image.convertTo(wide, CV_16U, 256.0);
  if (sigma <= 0.0) return wide;
  const int pad = std::min(image.cols, static_cast<int>(std::ceil(3 * sigma)) + 1);
  cv::Mat padded, blurred;
  cv::copyMakeBorder(wide, padded, 0, 0, pad, pad, cv::BORDER_WRAP);
  cv::GaussianBlur(padded, blurred, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  return blurred(cv::Rect(pad, 0, image.cols, image.rows)).clone();
}

// Census SGM, sub-pixel refinement and speckle removal; disparity in rows (-1 = rejected) and
// the cost margin, both in the equirect layout.
void matchWithSgm(const cv::Mat& top, const cv::Mat& bottom, int disparities,
                  const DepthOptions& options, cv::Mat& disparity, cv::Mat& margin) {
  const double scale = top.rows / 512.0;
  const cv::Mat topGrey = toGrey(top);
  const cv::Mat topSmooth = blurWrapped(topGrey, options.blurSigma * scale);
  const cv::Mat bottomSmooth = blurWrapped(toGrey(bottom), options.blurSigma * scale);
  SgmParams params = options.sgm;
  params.disparities = disparities;
  const SgmResult match = semiGlobalMatch(topSmooth.t(), bottomSmooth.t(), topGrey.t(), params);
  cv::Mat refined = match.disparity;
  if (options.refineIterations > 0) {
    cv::Mat topFloat, bottomFloat;
    cv::Mat(topSmooth.t()).convertTo(topFloat, CV_32F);
    cv::Mat(bottomSmooth.t()).convertTo(bottomFloat, CV_32F);
    refineSubpixel(topFloat, bottomFloat, refined,
                   std::max(1, static_cast<int>(std::lround(options.refineRadius * scale))),
                   options.refineIterations);
  }
  disparity = refined.t();
  margin = match.margin.t();
  removeSpeckles(disparity, std::max(4, static_cast<int>(200 * scale * scale)));
}

}  // namespace

int disparityRange(int height, double baseline, double minDepth) {
  const double radians = disparityFromDepth(kPi / 2, minDepth, baseline);
  const int rows = static_cast<int>(std::ceil(radians * height / kPi)) + 1;
  return std::clamp((rows + 15) / 16 * 16, 16, std::max(16, height / 2));
}

DepthResult estimateDepth(const cv::Mat& top, const cv::Mat& bottom, double baseline,
                          const DepthOptions& options) {
  validate(top, bottom, baseline, options);
  const Equirect grid = Equirect::of(top);
  const double scale = grid.height / 512.0;
  DepthResult result;
  result.disparities = disparityRange(grid.height, baseline, options.minDepth);

  cv::Mat disparity, margin;
  if (options.matcher == Matcher::Sgbm) {
    disparity = sgbmDisparity(top.t(), bottom.t(), result.disparities).t();
  } else {
    matchWithSgm(top, bottom, result.disparities, options, disparity, margin);
  }

  // Depth by Eq. 2 from the checked disparities; the rest is 0 for now.
  cv::Mat valid = disparity > 0.f;
  cv::Mat depth = depthFromRowDisparity(cv::max(disparity, 0.f), baseline);
  depth.setTo(0.f, ~valid);

  result.confidence = cv::Mat::zeros(depth.size(), CV_32F);
  for (int v = 0; v < grid.height; ++v) {
    const float sine = static_cast<float>(std::sin(grid.polarAngle(v)));
    const bool polar = sine < options.poleSine;
    float* d = depth.ptr<float>(v);
    float* c = result.confidence.ptr<float>(v);
    for (int u = 0; u < grid.width; ++u) {
      if (!(d[u] > 0.f) || !std::isfinite(d[u])) {
        d[u] = 0.f;
        continue;
      }
      if (options.matcher == Matcher::Sgbm) {
        c[u] = 1.f;
        continue;
      }
      if (polar) {
        d[u] = 0.f;  // too close to the pole to trust: refilled below
        continue;
      }
      c[u] = std::min(1.f, margin.at<float>(v, u) / kConfidentMargin) * std::min(1.f, sine);
    }
  }
  result.measured = depth > 0.f;
  if (options.matcher == Matcher::Sgbm) {
    result.depth = depth;
    return result;
  }

  cv::Mat filled = depth.clone();
  fillOcclusions(filled, disparity, 2.f);
  fillPolarCaps(filled);
  fillSmoothly(filled);
  // Filled pixels take part in the edge-aware pass only weakly, so the measured depth on the
  // same side of an image edge decides their value.
  cv::Mat weight = cv::max(result.confidence, kFilledConfidence);
  weight.setTo(kFilledConfidence, ~result.measured);
  const int radius = std::max(1, static_cast<int>(std::lround(options.smoothRadius * scale)));
  cv::Mat smoothed = jointBilateral(filled, toGrey(top), weight, radius, options.smoothColourSigma);
  if (!options.smooth) depth.copyTo(smoothed, result.measured);
  result.depth = smoothed;
  result.confidence.setTo(kFilledConfidence, ~result.measured & (result.depth > 0.f));
  return result;
}

}  // namespace rig::depth
