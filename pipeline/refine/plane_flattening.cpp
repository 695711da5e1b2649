// Plane flattening (see plane_flattening.h). The steps and constants are those that were
// measured (pipeline/refine/README.md, "Plane flattening").
#include "pipeline/refine/plane_flattening.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/parallel_for.h"
#include "pipeline/normals/manhattan.h"

namespace rig::refine {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kLogFloor = 1e-4f;  // reflectance below this is taken as this before the log
constexpr int kOffsetBins = 200;
constexpr int kPlanesPerAxis = 4;

void requireMap(const cv::Mat& map, int type, const cv::Size& size, const char* what) {
  if (map.type() != type || map.size() != size) {
    throw Error(std::string("plane flattening: ") + what + " is " + std::to_string(map.cols) + "x" +
                std::to_string(map.rows) + " " + cv::typeToString(map.type()) + ", expected " +
                std::to_string(size.width) + "x" + std::to_string(size.height) + " " +
                cv::typeToString(type));
  }
}

void requireOptions(const PlaneFlatteningOptions& options) {
  auto require = [](bool ok, const std::string& what, double value) {
    if (!ok)
      throw Error("plane flattening: " + what + " " + std::to_string(value) + " is out of range");
  };
  require(options.sigmaPixels > 0 && options.sigmaPixels <= 1000, "sigma", options.sigmaPixels);
  require(options.edgeLog > 0, "edge", options.edgeLog);
  require(options.minRegionShare >= 0 && options.minRegionShare < 1, "minimum region share",
          options.minRegionShare);
  require(options.axisCosine > 0 && options.axisCosine < 1, "axis cosine", options.axisCosine);
  require(options.minPlaneShare >= 0 && options.minPlaneShare < 1, "minimum plane share",
          options.minPlaneShare);
}

// Whether any finite normal is near horizontal (a wall to take the yaw from).
bool hasWallNormals(const cv::Mat& normal) {
  for (int v = 0; v < normal.rows; ++v) {
    const auto* row = normal.ptr<cv::Vec3f>(v);
    for (int u = 0; u < normal.cols; ++u) {
      const cv::Vec3f& n = row[u];
      if (std::isfinite(n[0]) && std::isfinite(n[1]) && std::isfinite(n[2]) &&
          std::abs(n[1]) < 0.5f && n[0] * n[0] + n[2] * n[2] >= 1e-6f) {
        return true;
      }
    }
  }
  return false;
}

// Union-find over region labels, to join the regions that meet across the seam.
int findRoot(std::vector<int>& parent, int label) {
  while (parent[label] != label) {
    parent[label] = parent[parent[label]];
    label = parent[label];
  }
  return label;
}

// Gaussian blur that wraps the seam (columns) and reflects at the poles (rows).
cv::Mat blurWrapped(const cv::Mat& image, double sigma) {
  const int pad = std::min(image.cols, static_cast<int>(4 * sigma) + 1);  // the kernel's reach
  cv::Mat padded, blurred;
  cv::copyMakeBorder(image, padded, 0, 0, pad, pad, cv::BORDER_WRAP);
  cv::GaussianBlur(padded, blurred, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
  return blurred.colRange(pad, pad + image.cols).clone();
}

// The median of values (reordered).
float medianOf(std::vector<float>& values) {
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + middle, values.end());
  float median = values[middle];
  if (values.size() % 2 == 0) {
    median = 0.5f * (median + *std::max_element(values.begin(), values.begin() + middle));
  }
  return median;
}

// Largest per-channel |log R| step from each pixel to its four neighbours (wrapping the seam).
cv::Mat edgeStrength(const cv::Mat& logReflectance) {
  const int rows = logReflectance.rows, cols = logReflectance.cols;
  cv::Mat right(rows, cols, CV_32F, cv::Scalar(0)), down(rows, cols, CV_32F, cv::Scalar(0));
  auto step = [](const cv::Vec3f& a, const cv::Vec3f& b) {
    return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
  };
  for (int v = 0; v < rows; ++v) {
    const auto* row = logReflectance.ptr<cv::Vec3f>(v);
    const auto* next = v + 1 < rows ? logReflectance.ptr<cv::Vec3f>(v + 1) : nullptr;
    for (int u = 0; u < cols; ++u) {
      right.at<float>(v, u) = step(row[u], row[(u + 1) % cols]);
      if (next) down.at<float>(v, u) = step(row[u], next[u]);
    }
  }
  cv::Mat edge(rows, cols, CV_32F);
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      const float up = v > 0 ? down.at<float>(v - 1, u) : 0.f;
      const float left = right.at<float>(v, (u + cols - 1) % cols);
      edge.at<float>(v, u) = std::max({right.at<float>(v, u), left, down.at<float>(v, u), up});
    }
  }
  return edge;
}

// The planes of one axis: its pixels grouped by offset n.X around the histogram's fullest bins.
void addPlanesOfAxis(const cv::Vec3f& axis, const cv::Mat& normal, const cv::Mat& points,
                     const cv::Mat& valid, const PlaneFlatteningOptions& options, cv::Mat& used,
                     std::vector<cv::Mat>& planes) {
  const int pixels = normal.rows * normal.cols;
  cv::Mat onAxis(normal.size(), CV_8U, cv::Scalar(0));
  cv::Mat offset(normal.size(), CV_32F, cv::Scalar(0));
  std::vector<float> offsets;
  for (int v = 0; v < normal.rows; ++v) {
    for (int u = 0; u < normal.cols; ++u) {
      // Written as !(a > b) so that a NaN normal belongs to no axis.
      if (!valid.at<uchar>(v, u) || !(normal.at<cv::Vec3f>(v, u).dot(axis) > options.axisCosine)) {
        continue;
      }
      onAxis.at<uchar>(v, u) = 1;
      offset.at<float>(v, u) = points.at<cv::Vec3f>(v, u).dot(axis);
      offsets.push_back(offset.at<float>(v, u));
    }
  }
  const double minPixels = options.minPlaneShare * pixels;
  if (offsets.size() < minPixels) return;
  // The histogram spans the 1st to 99th percentile, so a few far outliers (stereo through a
  // window) cannot widen its bins past a plane's tolerance.
  std::vector<float> sorted = offsets;
  std::sort(sorted.begin(), sorted.end());
  const double low = sorted[sorted.size() / 100];
  const double high = sorted[sorted.size() - 1 - sorted.size() / 100];
  const double binWidth = std::max(1e-6, (high - low) / kOffsetBins);
  std::vector<std::vector<float>> bins(kOffsetBins);
  for (float o : offsets) {
    if (o < low || o > high) continue;
    bins[std::min(kOffsetBins - 1, static_cast<int>((o - low) / binWidth))].push_back(o);
  }
  std::vector<int> order(kOffsetBins);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return bins[a].size() > bins[b].size(); });
  std::vector<double> centres;
  for (int k = 0; k < kOffsetBins && static_cast<int>(centres.size()) < kPlanesPerAxis; ++k) {
    if (bins[order[k]].empty()) break;
    // The plane's offset is its fullest bin's median, not the bin's centre (half a bin away).
    const double centre = medianOf(bins[order[k]]);
    const double tolerance = 0.05 * std::abs(centre) + 0.03;
    // A bin within an earlier plane's reach is that plane again, not a sliver of its own.
    if (std::any_of(centres.begin(), centres.end(),
                    [&](double c) { return std::abs(c - centre) < tolerance; })) {
      continue;
    }
    centres.push_back(centre);
    cv::Mat mask(normal.size(), CV_8U, cv::Scalar(0));
    int count = 0;
    for (int v = 0; v < normal.rows; ++v) {
      for (int u = 0; u < normal.cols; ++u) {
        if (onAxis.at<uchar>(v, u) && !used.at<uchar>(v, u) &&
            std::abs(offset.at<float>(v, u) - centre) < tolerance) {
          mask.at<uchar>(v, u) = 1;
          ++count;
        }
      }
    }
    if (count < minPixels) continue;
    used |= mask;
    planes.push_back(mask);
  }
}

}  // namespace

PlaneFlattening planeFlattening(const cv::Mat& reflectanceLinear, const cv::Mat& normal,
                                const cv::Mat& depth, const PlaneFlatteningOptions& options,
                                int threads) {
  requireEquirect(reflectanceLinear, "plane flattening: reflectance");
  const cv::Size size = reflectanceLinear.size();
  requireMap(reflectanceLinear, CV_32FC3, size, "the reflectance");
  requireMap(normal, CV_32FC3, size, "the normal map");
  requireMap(depth, CV_32F, size, "the depth map");
  requireOptions(options);
  const int rows = size.height, cols = size.width, pixels = rows * cols;

  cv::Mat logReflectance;
  cv::max(reflectanceLinear, cv::Scalar::all(kLogFloor), logReflectance);
  cv::log(logReflectance, logReflectance);
  cv::Mat logLuminance;
  cv::transform(logReflectance, logLuminance, cv::Matx13f(1.f / 3, 1.f / 3, 1.f / 3));
  const cv::Mat edge = edgeStrength(logReflectance);

  const Equirect grid = Equirect::of(depth);
  cv::Mat points(size, CV_32FC3);
  cv::Mat valid(size, CV_8U);
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      const float d = depth.at<float>(v, u);
      const bool ok = std::isfinite(d) && d > 0;
      valid.at<uchar>(v, u) = ok;
      const Eigen::Vector3d x = grid.direction(u, v) * (ok ? d : 0.0);
      points.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>(x.x()), static_cast<float>(x.y()),
                                             static_cast<float>(x.z()));
    }
  }

  std::vector<cv::Vec3f> axes = {cv::Vec3f(0.f, 1.f, 0.f), cv::Vec3f(0.f, -1.f, 0.f)};
  if (hasWallNormals(normal)) {
    const double yaw = normals::dominantYawDegrees(normal) * kPi / 180.0;
    for (int k = 0; k < 4; ++k) {
      const double a = yaw + k * kPi / 2;
      axes.emplace_back(static_cast<float>(std::cos(a)), 0.f, static_cast<float>(std::sin(a)));
    }
  }
  std::vector<cv::Mat> planes;  // CV_8U masks, one per plane
  cv::Mat used(size, CV_8U, cv::Scalar(0));
  for (const cv::Vec3f& axis : axes)
    addPlanesOfAxis(axis, normal, points, valid, options, used, planes);

  PlaneFlattening result;
  result.logField = cv::Mat(size, CV_32F, cv::Scalar(0));
  const double sigma = options.sigmaPixels * rows / 512.0;
  const double minRegionPixels = options.minRegionShare * pixels;
  // One plane per thread, each field kept apart and summed after.
  const int planeCount = static_cast<int>(planes.size());
  std::vector<double> regionPixels(planeCount, 0), planePixels(planeCount, 0);
  std::vector<char> flattened(planeCount, 0);
  std::vector<cv::Mat> contributions(planeCount);
  std::vector<cv::Range> bands(planeCount);
  parallelFor(planeCount, threads, 1, [&](int index) {
    const cv::Mat& plane = planes[index];
    cv::Mat inner = plane & (edge < options.edgeLog);
    cv::Mat labels;
    const int count = cv::connectedComponents(inner, labels, 4, CV_32S);
    std::vector<int> parent(count);
    std::iota(parent.begin(), parent.end(), 0);
    for (int v = 0; v < rows; ++v) {
      const int a = labels.at<int>(v, 0), b = labels.at<int>(v, cols - 1);
      if (a > 0 && b > 0) parent[findRoot(parent, a)] = findRoot(parent, b);
    }
    std::vector<std::vector<float>> values(count);
    int firstRow = rows, lastRow = -1;
    for (int v = 0; v < rows; ++v) {
      int* label = labels.ptr<int>(v);
      const float* luminance = logLuminance.ptr<float>(v);
      const uchar* on = plane.ptr<uchar>(v);
      for (int u = 0; u < cols; ++u) {
        if (on[u]) {
          firstRow = std::min(firstRow, v);
          lastRow = v;
        }
        if (label[u] == 0) continue;
        label[u] = findRoot(parent, label[u]);
        values[label[u]].push_back(luminance[u]);
      }
    }
    std::vector<float> median(count, 0.f);
    std::vector<char> setsField(count, 0);
    for (int label = 1; label < count; ++label) {
      if (values[label].empty() || values[label].size() < minRegionPixels) continue;
      median[label] = medianOf(values[label]);
      setsField[label] = 1;
    }
    // The blur needs only the plane's rows and the kernel's reach around them; beyond are zeros.
    const int reach = static_cast<int>(4 * sigma) + 1;
    const cv::Range band(std::max(0, firstRow - reach), std::min(rows, lastRow + 1 + reach));
    cv::Mat residual(band.size(), cols, CV_32F, cv::Scalar(0));
    cv::Mat weight(band.size(), cols, CV_32F, cv::Scalar(0));
    for (int v = band.start; v < band.end; ++v) {
      const int* label = labels.ptr<int>(v);
      const float* luminance = logLuminance.ptr<float>(v);
      for (int u = 0; u < cols; ++u) {
        if (label[u] == 0 || !setsField[label[u]]) continue;
        residual.at<float>(v - band.start, u) = luminance[u] - median[label[u]];
        weight.at<float>(v - band.start, u) = 1.f;
        ++regionPixels[index];
      }
    }
    if (regionPixels[index] == 0) return;
    const cv::Mat blurredResidual = blurWrapped(residual, sigma);
    const cv::Mat blurredWeight = blurWrapped(weight, sigma);
    cv::Mat membership;
    if (options.feather) {
      cv::Mat mask;
      plane.rowRange(band).convertTo(mask, CV_32F);
      membership = blurWrapped(mask, sigma);
    }
    cv::Mat& field = contributions[index];
    field = cv::Mat(band.size(), cols, CV_32F, cv::Scalar(0));
    bands[index] = band;
    for (int v = band.start; v < band.end; ++v) {
      const uchar* on = plane.ptr<uchar>(v);
      float* out = field.ptr<float>(v - band.start);
      for (int u = 0; u < cols; ++u) {
        if (on[u]) ++planePixels[index];
        if (!options.feather && !on[u]) continue;
        const float w = blurredWeight.at<float>(v - band.start, u);
        if (w <= 1e-3f) continue;
        const float value = blurredResidual.at<float>(v - band.start, u) / w;
        out[u] = options.feather ? value * membership.at<float>(v - band.start, u) : value;
      }
    }
    flattened[index] = 1;
  });
  // Summed in plane order, so the result does not depend on the threads.
  for (int index = 0; index < planeCount; ++index) {
    if (!flattened[index]) continue;
    cv::Mat bandOfField = result.logField.rowRange(bands[index]);
    bandOfField += contributions[index];
  }
  // Where dividing would lift a channel above 1, the field is limited to what the brightest
  // channel allows, so the reflectance needs no clip (no hue shift) and reflectance x shading
  // stays exactly what the refinement explained.
  for (int v = 0; v < rows; ++v) {
    float* field = result.logField.ptr<float>(v);
    const auto* r = reflectanceLinear.ptr<cv::Vec3f>(v);
    for (int u = 0; u < cols; ++u) {
      const float brightest = std::max({r[u][0], r[u][1], r[u][2], kLogFloor});
      field[u] = std::max(field[u], std::log(std::min(brightest, 1.f)));
    }
  }
  for (int index = 0; index < planeCount; ++index) result.planes += flattened[index];
  result.planeShare = std::accumulate(planePixels.begin(), planePixels.end(), 0.0) / pixels;
  result.regionShare = std::accumulate(regionPixels.begin(), regionPixels.end(), 0.0) / pixels;
  return result;
}

namespace {

// image x exp(sign x logField) per channel.
cv::Mat timesExpOfField(const cv::Mat& image, const cv::Mat& logField, float sign,
                        const char* what) {
  requireMap(image, CV_32FC3, image.size(), what);
  requireMap(logField, CV_32F, image.size(), "the field");
  cv::Mat factor;
  cv::exp(sign * logField, factor);
  cv::Mat factor3;
  cv::merge(std::vector<cv::Mat>{factor, factor, factor}, factor3);
  return image.mul(factor3);
}

}  // namespace

cv::Mat flattenReflectance(const cv::Mat& reflectanceLinear, const cv::Mat& logField) {
  if (reflectanceLinear.empty()) return {};
  cv::Mat out = timesExpOfField(reflectanceLinear, logField, -1.f, "the reflectance");
  // A field from planeFlattening never lifts a channel above 1; another one may.
  cv::min(out, cv::Scalar::all(1.0), out);
  cv::max(out, cv::Scalar::all(0.0), out);
  return out;
}

cv::Mat unflattenShading(const cv::Mat& shading, const cv::Mat& logField) {
  if (shading.empty()) return {};
  return timesExpOfField(shading, logField, 1.f, "the shading");
}

}  // namespace rig::refine
