// The metrics of DESIGN.md ("Metrics"): the one implementation used by `rig eval` and tests.
#pragma once

#include <opencv2/core.hpp>

namespace rig::eval {

// "full" = every row; "mid" = rows 72-439 of 512, scaled for other heights (Equirect::midBegin).
enum class Region { Full, Mid };

struct DepthScores {
  double absRel = 0;      // mean |d - d*| / d*, a missing prediction counts as d = 0 (error 1)
  double rmse = 0;        // metres
  double delta1 = 0;      // share with max(d/d*, d*/d) < 1.25
  double validShare = 0;  // share of ground-truth pixels that have a prediction (d > 0)
  long pixels = 0;        // ground-truth pixels evaluated
};

// pred, gt: CV_32F radial depth in metres, 0 (or negative, or non-finite) = none. Same size
// required. RMSE also counts a hole as d = 0 (its error is d*); a hole is never within 1.25.
DepthScores depthScores(const cv::Mat& pred, const cv::Mat& gt, Region region);

// pred, gt: CV_32FC3 normals; pixels where gt is (0,0,0) or non-finite are skipped; pred is
// normalised first (a zero or non-finite prediction counts as 90 degrees). Mean angle in
// degrees. Throws rig::Error if the region has no valid ground-truth normal.
double normalMaeDegrees(const cv::Mat& pred, const cv::Mat& gt, Region region);

// pred, gt: CV_8UC3 sRGB PNG values (or CV_32FC3 in [0,1]); s = sum(p g)/sum(p^2) over the
// region's pixels and channels, then mean((s p - g)^2).
double reflectanceSmse(const cv::Mat& pred, const cv::Mat& gt, Region region);
// The scale s of reflectanceSmse (0 for an all-black prediction, which has no best scale).
double reflectanceScale(const cv::Mat& pred, const cv::Mat& gt, Region region);
// Reflectance as [0, 1] floats, from 8-bit codes or floats (as is); throws rig::Error otherwise.
cv::Mat reflectanceUnits(const cv::Mat& image);

// pred, gt: CV_32FC3 linear HDR maps of one size; pred scaled by least squares to gt, both
// tone-mapped by clip((x/m)^(1/2.2), 0, 1), m = 99th percentile of gt luminance; PSNR in dB.
// A perfect match (MSE <= kPsnrFloorMse) scores kPsnrCapDb instead of infinity, so the number
// stays printable and valid JSON. Throws rig::Error for non-finite input or a black gt.
double illuminationPsnr(const cv::Mat& pred, const cv::Mat& gt);

inline constexpr double kPsnrCapDb = 100.0;
inline constexpr double kPsnrFloorMse = 1e-10;  // 10 log10(1 / 1e-10) = 100 dB

// The `fraction` quantile (0.99 = 99th percentile) of luminance 0.2126 R + 0.7152 G + 0.0722 B
// of a CV_32FC3 image, interpolating linearly between the two nearest ranks (as numpy does).
double luminancePercentile(const cv::Mat& rgb, double fraction);

}  // namespace rig::eval
