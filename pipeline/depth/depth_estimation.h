// Dense depth from a rectified top/bottom equirect pair: our SGM matcher or OpenCV's StereoSGBM.
#pragma once

#include <opencv2/core.hpp>

#include "pipeline/depth/sgm.h"

namespace rig::depth {

enum class Matcher {
  Sgm,   // census SGM, 8 paths wrapped at the seam, checks, confidence, filled holes and poles
  Sgbm,  // OpenCV StereoSGBM on the transposed pair, the baseline: holes stay 0
};

struct DepthOptions {
  Matcher matcher = Matcher::Sgm;
  // The disparity range covers points at least this far away (metres, at the equator).
  double minDepth = 0.5;
  // Gaussian pre-smoothing (pixels, at 512 rows) before the census: 8-bit noise and texture
  // aliasing otherwise flip census bits.
  double blurSigma = 0.5;
  // Where sin(polar angle) is below this, disparity is too small to carry depth (its relative
  // error grows as 1 / sin): those pixels are filled from their surroundings.
  double poleSine = 0.3;
  // Sub-pixel refinement by intensity alignment: window radius (pixels at 512 rows) and
  // Gauss-Newton steps (0 keeps the parabola fit of the aggregated cost). Off by default: on
  // lrg360 it did not help (bedroom AbsRel 0.076 with 3 steps, 0.074 without).
  int refineRadius = 3;
  int refineIterations = 0;
  // Final edge-aware smoothing of the depth guided by the top image (SGM only).
  bool smooth = true;
  int smoothRadius = 12;            // pixels at 512 rows
  double smoothColourSigma = 12.0;  // 8-bit grey levels
  SgmParams sgm;                    // `disparities` is replaced by disparityRange() of the input
};

struct DepthResult {
  cv::Mat depth;        // CV_32F radial metres, finite; 0 = no depth (only the SGBM baseline)
  cv::Mat confidence;   // CV_32F in [0, 1]; 0 where no depth, low where filled
  cv::Mat measured;     // CV_8U, 255 where depth came from a checked match rather than a fill
  int disparities = 0;  // search range used, in rows
};

// Disparity search range (rows, a multiple of 16) that reaches points `minDepth` metres away
// at the equator, where disparity is largest, for an image `height` rows high.
int disparityRange(int height, double baseline, double minDepth);

// top, bottom: CV_8UC3 RGB or CV_8UC1, same size, W = 2H, rectified (DESIGN.md). Throws
// rig::Error for mismatched or non-equirect images, and a baseline or options.minDepth that is
// not finite and > 0.
DepthResult estimateDepth(const cv::Mat& top, const cv::Mat& bottom, double baseline,
                          const DepthOptions& options = {});

}  // namespace rig::depth
