// Gloss correction of the refined reflectance (see gloss_correction.h). Every step mirrors
// tools/shading/fit_gloss_corrector.py's `features` and `factor`, which fitted the weights;
// tests/refine/gloss_correction_test.cpp holds the two to the same numbers on a golden case.
#include "pipeline/refine/gloss_correction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/color.h"
#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/parallel_for.h"
#include "pipeline/core/rotate.h"
#include "pipeline/refine/gloss_corrector_weights.h"

namespace rig::refine {

namespace {

constexpr int kFeatures = 8;
constexpr int kHidden = 16;

void requireImage(const cv::Mat& image, int type, const cv::Size& size, const char* what) {
  if (image.type() != type || image.size() != size) {
    const char* kind = type == CV_32FC3 ? "3-channel float" : "1-channel float";
    throw Error(std::string("gloss correction: ") + what + " is " + std::to_string(image.cols) +
                "x" + std::to_string(image.rows) + " with " + std::to_string(image.channels()) +
                " channel(s), expected " + std::to_string(size.width) + "x" +
                std::to_string(size.height) + " " + kind);
  }
}

cv::Mat channelMean(const cv::Mat& rgb) {
  cv::Mat out;
  cv::transform(rgb, out, cv::Matx13f(1.f / 3, 1.f / 3, 1.f / 3));
  return out;
}

cv::Mat blurred(const cv::Mat& image, double sigma) {
  cv::Mat out;
  cv::GaussianBlur(image, out, cv::Size(0, 0), sigma);
  return out;
}

// The bottom image seen from the top camera through the top's depth: each top pixel's point,
// looked up in the bottom camera at (0, baseline, 0); bilinear, wrapping the seam and the poles.
cv::Mat bottomSeenFromTop(const cv::Mat& bottomLinear, const cv::Mat& depth, double baseline,
                          int threads) {
  const Equirect grid = Equirect::of(depth);
  cv::Mat mapU(depth.size(), CV_32F), mapV(depth.size(), CV_32F);
  const Eigen::Vector3d bottomCamera(0, baseline, 0);
  parallelRanges(depth.rows, threads, 16, [&](int first, int last) {
    for (int v = first; v < last; ++v) {
      const float* d = depth.ptr<float>(v);
      float* mu = mapU.ptr<float>(v);
      float* mv = mapV.ptr<float>(v);
      for (int u = 0; u < depth.cols; ++u) {
        const Eigen::Vector2d at = grid.pixel(d[u] * grid.direction(u, v) - bottomCamera);
        mu[u] = static_cast<float>(at.x() + kRemapPad);
        mv[u] = static_cast<float>(at.y() + kRemapPad);
      }
    }
  });
  cv::Mat out;
  cv::remap(padForRemap(bottomLinear), out, mapU, mapV, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

// min over shifts (dv, du) in [-r, r]^2 of |top - bottom moved by (dv, du)| / top: columns wrap,
// rows repeat at the poles (a pixel or two of depth error is not gloss).
cv::Mat searchedDisagreement(const cv::Mat& top, const cv::Mat& bottom, int radius, int threads) {
  cv::Mat best(top.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  const int w = top.cols;
  const int h = top.rows;
  parallelRanges(h, threads, 16, [&](int first, int last) {
    for (int v = first; v < last; ++v) {
      const float* t = top.ptr<float>(v);
      float* out = best.ptr<float>(v);
      for (int dv = -radius; dv <= radius; ++dv) {
        const float* b = bottom.ptr<float>(std::clamp(v - dv, 0, h - 1));
        for (int du = -radius; du <= radius; ++du) {
          for (int u = 0; u < w; ++u) {
            const float moved = b[((u - du) % w + w) % w];
            out[u] = std::min(out[u], std::abs(t[u] - moved) / std::max(t[u], 1e-4f));
          }
        }
      }
    }
  });
  return best;
}

// numpy's median: the mean of the two middle values for an even count.
float median(const cv::Mat& values) {
  std::vector<float> v(values.begin<float>(), values.end<float>());
  const size_t half = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + half, v.end());
  const float upper = v[half];
  if (v.size() % 2 == 1) return upper;
  const float lower = *std::max_element(v.begin(), v.begin() + half);
  return 0.5f * (lower + upper);
}

// The MLP over one row of pixels (features: 8 x width, column-major, as CV_32FC(8) stores
// them), writing exp of its clamped output. Eigen's matrix products and its vectorised tanh/exp
// (SSE/AVX or NEON) make it ~10x faster than a scalar loop over std::tanh; their results agree
// with the fitting script's torch to ~1e-6.
void correctorRow(const float* features, int width, float* factor) {
  using namespace gloss_weights;
  using Weights = Eigen::Matrix<float, kHidden, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const Eigen::Matrix<float, kFeatures, Eigen::Dynamic>> x(features, kFeatures,
                                                                            width);
  const Eigen::Map<const Weights> first(kFirstWeight, kHidden, kFeatures);
  const Eigen::Map<const Weights> second(kSecondWeight, kHidden, kHidden);
  const Eigen::Map<const Eigen::Matrix<float, kHidden, 1>> firstBias(kFirstBias);
  const Eigen::Map<const Eigen::Matrix<float, kHidden, 1>> secondBias(kSecondBias);
  const Eigen::Map<const Eigen::Matrix<float, 1, kHidden>> third(kThirdWeight);
  const Eigen::MatrixXf h1 = ((first * x).colwise() + firstBias).array().tanh().matrix();
  const Eigen::MatrixXf h2 = ((second * h1).colwise() + secondBias).array().tanh().matrix();
  Eigen::Map<Eigen::Array<float, 1, Eigen::Dynamic>> out(factor, width);
  out = ((third * h2).array() + kThirdBias[0]).cwiseMax(-1.5f).cwiseMin(0.5f).exp();
}

static_assert(sizeof gloss_weights::kFirstWeight == sizeof(float) * kHidden * kFeatures);
static_assert(sizeof gloss_weights::kSecondWeight == sizeof(float) * kHidden * kHidden);
static_assert(sizeof gloss_weights::kThirdWeight == sizeof(float) * kHidden);

}  // namespace

cv::Mat glossFeatures(const cv::Mat& topLinear, const cv::Mat& bottomLinear, const cv::Mat& depth,
                      const cv::Mat& reflectanceSrgb, double baselineMetres, int threads) {
  requireEquirect(depth, "gloss correction: depth");
  requireImage(depth, CV_32F, depth.size(), "depth");
  requireImage(topLinear, CV_32FC3, depth.size(), "top image");
  requireImage(bottomLinear, CV_32FC3, depth.size(), "bottom image");
  requireImage(reflectanceSrgb, CV_32FC3, depth.size(), "reflectance");
  if (!(baselineMetres > 0) || !std::isfinite(baselineMetres)) {
    throw Error("gloss correction: the baseline must be a positive number of metres");
  }
  // The fit's pixel scales are those of 512 rows; rounding half to even as Python's round().
  const double scale = depth.rows / 512.0;
  const double sigma = 2.0 * scale;
  const double wide = 8.0 * scale;
  const int window = 2 * std::max(1, static_cast<int>(std::nearbyint(4.0 * scale))) + 1;
  const int search = std::max(1, static_cast<int>(std::nearbyint(scale)));

  // A depth that is not finite (possible from a --depth file) is a hole, as 0 is: what the fit
  // saw for pixels without depth.
  // (|NaN| < inf is false, so one mask keeps exactly the finite values.)
  cv::Mat depthMetres = cv::Mat::zeros(depth.size(), CV_32F);
  depth.copyTo(depthMetres, cv::abs(depth) < std::numeric_limits<float>::infinity());

  const cv::Mat topLuminance = channelMean(topLinear);
  const cv::Mat top = blurred(topLuminance, sigma);
  const cv::Mat bottom = blurred(
      channelMean(bottomSeenFromTop(bottomLinear, depthMetres, baselineMetres, threads)), sigma);
  cv::Mat raw;
  cv::absdiff(top, bottom, raw);
  cv::divide(raw, cv::max(top, 1e-4), raw);
  const cv::Mat searched = searchedDisagreement(top, bottom, search, threads);

  cv::Mat logDepth;
  cv::log(cv::max(depthMetres, 0.05), logDepth);
  const cv::Mat kernel = cv::Mat::ones(window, window, CV_8U);
  cv::Mat dilated, eroded;
  cv::dilate(logDepth, dilated, kernel);
  cv::erode(logDepth, eroded, kernel);
  const cv::Mat depthRange = dilated - eroded;

  cv::Mat logImage;
  cv::log(topLuminance + 1e-3, logImage);
  const cv::Mat localMean = blurred(logImage, sigma);
  cv::Mat spread;
  cv::sqrt(cv::max(blurred(logImage.mul(logImage), sigma) - localMean.mul(localMean), 0.0), spread);
  cv::Mat logReflectance;
  cv::log(channelMean(reflectanceSrgb) + 0.01, logReflectance);

  const std::vector<cv::Mat> planes = {cv::min(raw, 2.0),
                                       cv::min(searched, 2.0),
                                       cv::min(blurred(raw, wide), 2.0),
                                       cv::min(blurred(searched, wide), 2.0),
                                       cv::min(depthRange, 3.0),
                                       spread,
                                       logImage - median(logImage),
                                       logReflectance - median(logReflectance)};
  cv::Mat features;
  cv::merge(planes, features);
  return features;
}

GlossCorrection glossCorrection(const cv::Mat& topLinear, const cv::Mat& bottomLinear,
                                const cv::Mat& depth, const cv::Mat& reflectanceSrgb,
                                double baselineMetres, int threads) {
  const cv::Mat features =
      glossFeatures(topLinear, bottomLinear, depth, reflectanceSrgb, baselineMetres, threads);
  GlossCorrection result;
  result.factor.create(depth.size(), CV_32F);
  parallelRanges(depth.rows, threads, 8, [&](int first, int last) {
    for (int v = first; v < last; ++v) {
      correctorRow(features.ptr<float>(v), depth.cols, result.factor.ptr<float>(v));
    }
  });
  // Never NaN, whatever slipped through (the features of finite inputs are finite).
  cv::patchNaNs(result.factor, 1.0);
  // sMSE (what the weights were fitted on) is blind to a global scale; the median at 1 keeps
  // the typical pixel's value, so little is clipped at 1 in applyGlossCorrection.
  result.factor /= median(result.factor);
  result.darkenedShare =
      cv::countNonZero(result.factor < 0.9f) / static_cast<double>(result.factor.total());
  result.meanFactor = cv::mean(result.factor)[0];
  return result;
}

const char* glossWeightsSource() {
  return gloss_weights::kSource;
}

cv::Mat applyGlossCorrection(const cv::Mat& reflectanceLinear, const cv::Mat& factor, int threads) {
  requireImage(reflectanceLinear, CV_32FC3, reflectanceLinear.size(), "reflectance");
  requireImage(factor, CV_32F, reflectanceLinear.size(), "factor");
  cv::Mat out(reflectanceLinear.size(), CV_32FC3);
  // Two powers per value, ~40 ms on one thread at 512x1024: split over the rows.
  parallelRanges(out.rows, threads, 16, [&](int first, int last) {
    for (int v = first; v < last; ++v) {
      const auto* in = reflectanceLinear.ptr<cv::Vec3f>(v);
      const float* k = factor.ptr<float>(v);
      auto* o = out.ptr<cv::Vec3f>(v);
      for (int u = 0; u < out.cols; ++u) {
        for (int c = 0; c < 3; ++c) {
          o[u][c] = srgbToLinear(std::min(1.f, linearToSrgb(in[u][c]) * k[u]));
        }
      }
    }
  });
  return out;
}

}  // namespace rig::refine
