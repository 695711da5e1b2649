// The metrics of DESIGN.md ("Metrics"): normal MAE, reflectance sMSE, depth scores, lighting PSNR.
#include "tools/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"

namespace rig::eval {

namespace {

constexpr double kRadiansToDegrees = 180.0 / 3.14159265358979323846;

std::string sizeText(const cv::Mat& image) {
  return std::to_string(image.cols) + "x" + std::to_string(image.rows);
}

void requireSameShape(const cv::Mat& pred, const cv::Mat& gt, const char* metric) {
  if (pred.empty() || gt.empty()) throw Error(std::string(metric) + ": empty image");
  if (pred.size() != gt.size()) {
    throw Error(std::string(metric) + ": prediction is " + sizeText(pred) +
                " but ground truth is " + sizeText(gt));
  }
  if (pred.channels() != gt.channels()) {
    throw Error(std::string(metric) + ": prediction has " + std::to_string(pred.channels()) +
                " channels but ground truth has " + std::to_string(gt.channels()));
  }
}

void requireType(const cv::Mat& image, int type, const char* metric, const char* expected) {
  if (image.type() != type) throw Error(std::string(metric) + ": expected " + expected + " input");
}

struct RowRange {
  int begin;
  int end;
};

RowRange rowsOf(const cv::Mat& image, Region region) {
  if (region == Region::Full) return {0, image.rows};
  const Equirect grid(image.cols, image.rows);
  return {grid.midBegin(), grid.midEnd()};
}

const char* regionName(Region region) {
  return region == Region::Full ? "full" : "mid";
}

bool isFinite(const cv::Vec3f& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

DepthScores depthScores(const cv::Mat& pred, const cv::Mat& gt, Region region) {
  requireSameShape(pred, gt, "depth");
  requireType(pred, CV_32FC1, "depth", "one-channel float");
  requireType(gt, CV_32FC1, "depth", "one-channel float");
  const RowRange rows = rowsOf(gt, region);
  double absRelSum = 0, squaredSum = 0;
  long within = 0, valid = 0, pixels = 0;
  for (int v = rows.begin; v < rows.end; ++v) {
    const float* p = pred.ptr<float>(v);
    const float* g = gt.ptr<float>(v);
    for (int u = 0; u < gt.cols; ++u) {
      const double truth = g[u];
      if (!(std::isfinite(truth) && truth > 0)) continue;
      ++pixels;
      // A hole is scored as d = 0: relative error 1, squared error d*^2, never within 1.25.
      const double d = std::isfinite(p[u]) && p[u] > 0 ? p[u] : 0.0;
      if (d > 0) {
        ++valid;
        if (std::max(d / truth, truth / d) < 1.25) ++within;
      }
      absRelSum += std::fabs(d - truth) / truth;
      squaredSum += (d - truth) * (d - truth);
    }
  }
  if (pixels == 0) {
    throw Error(std::string("depth: ground truth has no valid pixel in the ") + regionName(region) +
                " region");
  }
  DepthScores scores;
  scores.pixels = pixels;
  scores.absRel = absRelSum / pixels;
  scores.rmse = std::sqrt(squaredSum / pixels);
  scores.delta1 = static_cast<double>(within) / pixels;
  scores.validShare = static_cast<double>(valid) / pixels;
  return scores;
}

double normalMaeDegrees(const cv::Mat& pred, const cv::Mat& gt, Region region) {
  requireSameShape(pred, gt, "normal MAE");
  requireType(pred, CV_32FC3, "normal MAE", "3-channel float");
  requireType(gt, CV_32FC3, "normal MAE", "3-channel float");
  const RowRange rows = rowsOf(gt, region);
  double angleSum = 0;
  long pixels = 0;
  for (int v = rows.begin; v < rows.end; ++v) {
    const auto* p = pred.ptr<cv::Vec3f>(v);
    const auto* g = gt.ptr<cv::Vec3f>(v);
    for (int u = 0; u < gt.cols; ++u) {
      if (!isFinite(g[u]) || g[u] == cv::Vec3f(0, 0, 0)) continue;
      ++pixels;
      const cv::Vec3d truth(g[u]);
      const cv::Vec3d guess(p[u]);
      if (!isFinite(p[u]) || guess.dot(guess) == 0) {
        angleSum += 90.0;
        continue;
      }
      // atan2 of |cross| and dot is accurate at small angles, where acos(dot) loses digits;
      // neither vector needs to be normalised for it.
      const double sine = cv::norm(guess.cross(truth));
      angleSum += std::atan2(sine, guess.dot(truth)) * kRadiansToDegrees;
    }
  }
  if (pixels == 0) {
    throw Error(std::string("normal MAE: ground truth has no valid normal in the ") +
                regionName(region) + " region");
  }
  return angleSum / pixels;
}

cv::Mat reflectanceUnits(const cv::Mat& image) {
  cv::Mat out;
  if (image.depth() == CV_8U) {
    image.convertTo(out, CV_32F, 1.0 / 255.0);
  } else if (image.depth() == CV_32F) {
    out = image;
  } else {
    throw Error("reflectance sMSE: expected 8-bit or float input");
  }
  return out;
}

namespace {

// s = sum(p g) / sum(p^2) over the rows, on [0, 1] values.
double scaleOf(const cv::Mat& p, const cv::Mat& g, RowRange rows) {
  const int values = g.cols * g.channels();
  double pg = 0, pp = 0;
  for (int v = rows.begin; v < rows.end; ++v) {
    const float* pr = p.ptr<float>(v);
    const float* gr = g.ptr<float>(v);
    for (int i = 0; i < values; ++i) {
      pg += static_cast<double>(pr[i]) * gr[i];
      pp += static_cast<double>(pr[i]) * pr[i];
    }
  }
  // An all-black prediction has no best scale; scoring it unscaled (s = 0) gives mean(g^2).
  return pp > 0 ? pg / pp : 0.0;
}

}  // namespace

double reflectanceScale(const cv::Mat& pred, const cv::Mat& gt, Region region) {
  requireSameShape(pred, gt, "reflectance sMSE");
  return scaleOf(reflectanceUnits(pred), reflectanceUnits(gt), rowsOf(gt, region));
}

double reflectanceSmse(const cv::Mat& pred, const cv::Mat& gt, Region region) {
  requireSameShape(pred, gt, "reflectance sMSE");
  const cv::Mat p = reflectanceUnits(pred);
  const cv::Mat g = reflectanceUnits(gt);
  const RowRange rows = rowsOf(gt, region);
  const int values = g.cols * g.channels();
  const double scale = scaleOf(p, g, rows);
  double squaredSum = 0;
  for (int v = rows.begin; v < rows.end; ++v) {
    const float* pr = p.ptr<float>(v);
    const float* gr = g.ptr<float>(v);
    for (int i = 0; i < values; ++i) {
      const double e = scale * pr[i] - gr[i];
      squaredSum += e * e;
    }
  }
  const double count = static_cast<double>(rows.end - rows.begin) * values;
  if (count == 0) throw Error("reflectance sMSE: the region is empty");
  return squaredSum / count;
}

double luminancePercentile(const cv::Mat& rgb, double fraction) {
  requireType(rgb, CV_32FC3, "luminance percentile", "3-channel float");
  if (rgb.empty()) throw Error("luminance percentile: empty image");
  std::vector<double> luminance;
  luminance.reserve(rgb.total());
  for (int v = 0; v < rgb.rows; ++v) {
    const auto* row = rgb.ptr<cv::Vec3f>(v);
    for (int u = 0; u < rgb.cols; ++u) {
      luminance.push_back(0.2126 * row[u][0] + 0.7152 * row[u][1] + 0.0722 * row[u][2]);
    }
  }
  // Linear interpolation between the two nearest ranks (numpy's default percentile).
  const double position = std::clamp(fraction, 0.0, 1.0) * (luminance.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  std::nth_element(luminance.begin(), luminance.begin() + below, luminance.end());
  const double low = luminance[below];
  if (below + 1 >= luminance.size()) return low;
  const double high = *std::min_element(luminance.begin() + below + 1, luminance.end());
  return low + (position - below) * (high - low);
}

double illuminationPsnr(const cv::Mat& pred, const cv::Mat& gt) {
  requireSameShape(pred, gt, "illumination PSNR");
  requireType(pred, CV_32FC3, "illumination PSNR", "3-channel float");
  requireType(gt, CV_32FC3, "illumination PSNR", "3-channel float");
  if (!cv::checkRange(pred)) throw Error("illumination PSNR: prediction has non-finite values");
  if (!cv::checkRange(gt)) throw Error("illumination PSNR: ground truth has non-finite values");
  const double m = luminancePercentile(gt, 0.99);
  if (!(m > 0)) {
    throw Error("illumination PSNR: ground truth is black (99th percentile luminance is 0)");
  }
  const int values = gt.cols * 3;
  double pg = 0, pp = 0;
  for (int v = 0; v < gt.rows; ++v) {
    const float* pr = pred.ptr<float>(v);
    const float* gr = gt.ptr<float>(v);
    for (int i = 0; i < values; ++i) {
      pg += static_cast<double>(pr[i]) * gr[i];
      pp += static_cast<double>(pr[i]) * pr[i];
    }
  }
  const double scale = pp > 0 ? pg / pp : 0.0;
  // Negative radiance (possible after a negative scale) tone-maps to black rather than NaN.
  auto toneMap = [m](double x) { return std::min(1.0, std::pow(std::max(x, 0.0) / m, 1 / 2.2)); };
  double squaredSum = 0;
  for (int v = 0; v < gt.rows; ++v) {
    const float* pr = pred.ptr<float>(v);
    const float* gr = gt.ptr<float>(v);
    for (int i = 0; i < values; ++i) {
      const double e = toneMap(scale * pr[i]) - toneMap(gr[i]);
      squaredSum += e * e;
    }
  }
  const double mse = squaredSum / (static_cast<double>(gt.rows) * values);
  return mse > kPsnrFloorMse ? 10.0 * std::log10(1.0 / mse) : kPsnrCapDb;
}

}  // namespace rig::eval
