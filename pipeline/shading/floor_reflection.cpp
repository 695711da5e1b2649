// Floor plane from the depth, mirror images of both cameras by marching mirrored rays through
// the depth map, Fresnel weight, masked blur, least-squares fit of the stereo difference.
#include "pipeline/shading/floor_reflection.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/parallel_for.h"
#include "pipeline/envlight/map_sampling.h"

namespace rig::shading {

namespace {

// Normals within 25 degrees of straight up (y points down) may be floor; the plane test below
// does the rest.
constexpr float kUpCosine = 0.906f;
// The floor is looked for between these depths below the camera (metres), in bins this wide.
constexpr float kLowestCameraHeight = 0.2f;
constexpr float kHighestCameraHeight = 5.f;
constexpr float kHeightBin = 0.02f;
// A floor covering less of the image than this is not worth a fit.
constexpr double kMinFloorShare = 0.01;
// The march along a mirrored ray: geometric steps from kNearestStep to kFarthestStep metres.
constexpr int kMarchSteps = 48;
constexpr float kNearestStep = 0.05f;
constexpr float kFarthestStep = 20.f;
// The fit leaves out pixels brighter than kOutlierFactor x the floor's median, and top-bottom
// differences larger than kDifferenceFactor x that median.
constexpr float kOutlierFactor = 8.f;
constexpr float kDifferenceFactor = 4.f;
// A mirrored ray has hit a surface once it is this far behind it (metres).
constexpr float kHitSlack = 0.02f;

bool validDepth(float d) {
  return d > 0.f && std::isfinite(d);
}

void requireInputs(const cv::Mat& top, const cv::Mat& bottom, double baseline, const cv::Mat& depth,
                   const cv::Mat& normals, const FloorReflectionOptions& options) {
  requireEquirect(top, "floor reflection image");
  if (top.type() != CV_32FC3) throw Error("floor reflection: the top image must be RGB float");
  if (bottom.size() != top.size() || bottom.type() != CV_32FC3) {
    throw Error("floor reflection: the bottom image must be RGB float of the top's size");
  }
  if (!(baseline > 0.0) || !std::isfinite(baseline)) {
    throw Error("floor reflection: the baseline must be a finite number of metres > 0");
  }
  if (depth.size() != top.size() || depth.type() != CV_32F) {
    throw Error("floor reflection: the depth must be one float channel of the image's size");
  }
  if (normals.size() != top.size() || normals.type() != CV_32FC3) {
    throw Error("floor reflection: the normals must be three float channels of the image's size");
  }
  if (!(options.strength >= 0.f) || !std::isfinite(options.strength)) {
    throw Error("floor reflection: strength must be a finite number >= 0");
  }
  if (!(options.blurPixels >= 0.f) || !std::isfinite(options.blurPixels)) {
    throw Error("floor reflection: blur must be a finite number of pixels >= 0");
  }
  if (!(options.fresnelF0 >= 0.f && options.fresnelF0 <= 1.f)) {
    throw Error("floor reflection: F0 must be in [0, 1]");
  }
  if (!(options.planeTolerance > 0.f) || !std::isfinite(options.planeTolerance)) {
    throw Error("floor reflection: plane tolerance must be a positive number of metres");
  }
  if (!(options.edgeMarginPixels >= 0.f) || !std::isfinite(options.edgeMarginPixels)) {
    throw Error("floor reflection: edge margin must be a finite number of pixels >= 0");
  }
  if (options.traceHeight < 8) throw Error("floor reflection: trace height must be at least 8");
}

// Height below the camera (metres) of upward-facing points, or NaN where the pixel is not one.
cv::Mat upwardPointHeights(const cv::Mat& depth, const cv::Mat& normals) {
  const Equirect grid = Equirect::of(depth);
  cv::Mat heights(depth.size(), CV_32F, cv::Scalar::all(std::nanf("")));
  for (int v = 0; v < depth.rows; ++v) {
    const float down = static_cast<float>(std::sin(grid.latitude(v)));
    for (int u = 0; u < depth.cols; ++u) {
      const float d = depth.at<float>(v, u);
      const cv::Vec3f n = normals.at<cv::Vec3f>(v, u);
      if (validDepth(d) && n[1] < -kUpCosine) heights.at<float>(v, u) = d * down;
    }
  }
  return heights;
}

// The most common height of upward-facing points below the camera, refined to their mean within
// one bin of it; 0 when there are none.
double floorHeightOf(const cv::Mat& heights) {
  const int bins = static_cast<int>((kHighestCameraHeight - kLowestCameraHeight) / kHeightBin);
  std::vector<int> counts(bins, 0);
  for (int v = 0; v < heights.rows; ++v) {
    for (int u = 0; u < heights.cols; ++u) {
      const float h = heights.at<float>(v, u);
      if (!(h >= kLowestCameraHeight && h < kHighestCameraHeight)) continue;
      ++counts[std::min(bins - 1, static_cast<int>((h - kLowestCameraHeight) / kHeightBin))];
    }
  }
  const int best =
      static_cast<int>(std::max_element(counts.begin(), counts.end()) - counts.begin());
  if (counts[best] == 0) return 0;
  const double centre = kLowestCameraHeight + (best + 0.5) * kHeightBin;
  double sum = 0;
  long count = 0;
  for (int v = 0; v < heights.rows; ++v) {
    for (int u = 0; u < heights.cols; ++u) {
      const float h = heights.at<float>(v, u);
      if (std::fabs(h - centre) <= kHeightBin) {
        sum += h;
        ++count;
      }
    }
  }
  return count > 0 ? sum / count : centre;
}

float maxChannel(const cv::Vec3f& value) {
  return std::max({value[0], value[1], value[2]});
}

// Median over the mask's pixels of the largest channel.
float floorMedian(const cv::Mat& image, const cv::Mat& mask) {
  std::vector<float> values;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      if (mask.at<uint8_t>(v, u)) values.push_back(maxChannel(image.at<cv::Vec3f>(v, u)));
    }
  }
  if (values.empty()) return 0.f;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// Sum over the mask's pixels and the channels.
double maskedSum(const cv::Mat& image, const cv::Mat& mask) {
  const cv::Scalar mean = cv::mean(image, mask);
  return (mean[0] + mean[1] + mean[2]) * cv::countNonZero(mask);
}

// Schlick's approximation of the Fresnel reflectance at incidence cosine c.
float schlick(float f0, float c) {
  const float m = 1.f - std::clamp(c, 0.f, 1.f);
  const float m2 = m * m;
  return f0 + (1.f - f0) * m2 * m2 * m;
}

// Pixel (u, v) of a non-zero direction, rounded, u wrapped and v clamped into the grid.
cv::Point nearestPixel(const Equirect& grid, const Eigen::Vector3d& direction) {
  const Eigen::Vector2d pixel = grid.pixel(direction);
  const int u = (static_cast<int>(std::lround(pixel.x())) % grid.width + grid.width) % grid.width;
  const int v = std::clamp(static_cast<int>(std::lround(pixel.y())), 0, grid.height - 1);
  return {u, v};
}

// The Fresnel-weighted mirror image, seen from camera centre `eye`, at the floor pixels of a
// (reduced) top image: the top camera's view ray of each pixel meets the floor plane at X; the
// ray from `eye` to X is mirrored in the plane and marched through the top camera's depth map
// until it passes behind a surface, whose image is what the floor shows `eye` at X. Rays that
// leave the room reflect nothing.
cv::Mat traceMirrorImage(const cv::Mat& linear, const cv::Mat& depth, const cv::Mat& floor,
                         double floorHeight, double planeTolerance, const Eigen::Vector3d& eye,
                         float f0, int threads) {
  const Equirect grid = Equirect::of(depth);
  cv::Mat mirror(depth.size(), CV_32FC3, cv::Scalar::all(0));
  std::vector<float> steps(kMarchSteps);
  for (int i = 0; i < kMarchSteps; ++i) {
    steps[i] = kNearestStep *
               std::pow(kFarthestStep / kNearestStep, static_cast<float>(i) / (kMarchSteps - 1));
  }
  parallelFor(depth.rows, threads, 4, [&](int v) {
    for (int u = 0; u < depth.cols; ++u) {
      if (!floor.at<uint8_t>(v, u)) continue;
      const Eigen::Vector3d d = grid.direction(u, v);
      if (d.y() <= 1e-6) continue;
      const Eigen::Vector3d onFloor = d * (floorHeight / d.y());
      const Eigen::Vector3d view = (onFloor - eye).normalized();
      if (view.y() <= 1e-6) continue;
      const Eigen::Vector3d mirrored(view.x(), -view.y(), view.z());
      for (float t : steps) {
        const Eigen::Vector3d q = onFloor + t * mirrored;
        const cv::Point at = nearestPixel(grid, q);
        const float surface = depth.at<float>(at);
        if (!validDepth(surface) || q.norm() < surface - kHitSlack) continue;
        // At grazing angles the ray can pass behind the floor's own depth one texel away; the
        // floor does not reflect itself, so the march goes on.
        const double surfaceHeight = grid.direction(at.x, at.y).y() * surface;
        if (surfaceHeight > floorHeight - planeTolerance) continue;
        mirror.at<cv::Vec3f>(v, u) =
            linear.at<cv::Vec3f>(at) * schlick(f0, static_cast<float>(view.y()));
        break;
      }
    }
  });
  return mirror;
}

// The bottom image at the floor pixels of the top one, through the floor plane; 0 elsewhere.
cv::Mat bottomOnFloor(const cv::Mat& bottom, const cv::Mat& floor, double floorHeight,
                      double baseline) {
  const Equirect grid = Equirect::of(bottom);
  cv::Mat warped(bottom.size(), CV_32FC3, cv::Scalar::all(0));
  const Eigen::Vector3d bottomCentre(0, baseline, 0);
  for (int v = 0; v < bottom.rows; ++v) {
    for (int u = 0; u < bottom.cols; ++u) {
      if (!floor.at<uint8_t>(v, u)) continue;
      const Eigen::Vector3d d = grid.direction(u, v);
      if (d.y() <= 1e-6) continue;
      const Eigen::Vector3f seen =
          envlight::sampleMap(bottom, d * (floorHeight / d.y()) - bottomCentre);
      warped.at<cv::Vec3f>(v, u) = cv::Vec3f(seen.x(), seen.y(), seen.z());
    }
  }
  return warped;
}

// Gaussian blur of `image` over the non-zero pixels of `mask` only (normalised by the blurred
// mask), zero outside the mask.
cv::Mat blurWithinMask(const cv::Mat& image, const cv::Mat& mask, double sigma) {
  cv::Mat weight;
  mask.convertTo(weight, CV_32F, 1.0 / 255.0);
  if (sigma <= 0) {
    cv::Mat masked;
    cv::merge(std::vector<cv::Mat>(3, weight), masked);
    return image.mul(masked);
  }
  // The seam runs through the floor behind the rig: the columns wrap, the rows reflect.
  const int pad = std::min(image.cols, static_cast<int>(std::ceil(4 * sigma)));
  const cv::Rect inside(pad, 0, image.cols, image.rows);
  auto wrappedBlur = [&](const cv::Mat& in) {
    cv::Mat padded, blurredPadded;
    cv::copyMakeBorder(in, padded, 0, 0, pad, pad, cv::BORDER_WRAP);
    cv::GaussianBlur(padded, blurredPadded, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
    return blurredPadded(inside).clone();
  };
  cv::Mat blurred = wrappedBlur(image);
  const cv::Mat blurredWeight = wrappedBlur(weight);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const float w = blurredWeight.at<float>(v, u);
      cv::Vec3f& value = blurred.at<cv::Vec3f>(v, u);
      value = mask.at<uint8_t>(v, u) && w > 1e-3f ? value / w : cv::Vec3f(0, 0, 0);
    }
  }
  return blurred;
}

}  // namespace

FloorReflection estimateFloorReflection(const cv::Mat& top, const cv::Mat& bottom, double baseline,
                                        const cv::Mat& depth, const cv::Mat& normals,
                                        const FloorReflectionOptions& options) {
  requireInputs(top, bottom, baseline, depth, normals, options);
  FloorReflection result;
  if (options.strength == 0.f) return result;

  const cv::Mat heights = upwardPointHeights(depth, normals);
  result.floorHeight = floorHeightOf(heights);
  // A "floor" between or just below the two cameras would be warped and mirrored through
  // nonsense: it has to lie clearly below the bottom camera.
  if (result.floorHeight <= baseline + kLowestCameraHeight) {
    result.floorHeight = 0;
    return result;
  }
  cv::Mat distanceFromPlane = cv::abs(heights - result.floorHeight);
  // NaN (not upward-facing) compares false, so those pixels stay off the floor.
  result.floor = distanceFromPlane < options.planeTolerance;
  if (cv::countNonZero(result.floor) < kMinFloorShare * result.floor.total()) {
    result.floor.release();
    result.floorHeight = 0;
    return result;
  }

  // The mirror images are traced on a reduced copy: they are blurred by several pixels anyway.
  const int traceRows = std::min(top.rows, options.traceHeight);
  const cv::Size traceSize(2 * traceRows, traceRows);
  cv::Mat smallTop, smallDepth, smallFloor;
  cv::resize(top, smallTop, traceSize, 0, 0, cv::INTER_AREA);
  cv::resize(depth, smallDepth, traceSize, 0, 0, cv::INTER_NEAREST);
  cv::resize(result.floor, smallFloor, traceSize, 0, 0, cv::INTER_NEAREST);
  const double sigma = options.blurPixels * traceRows / 512.0;
  auto mirrorFrom = [&](const Eigen::Vector3d& eye) {
    const cv::Mat small =
        traceMirrorImage(smallTop, smallDepth, smallFloor, result.floorHeight,
                         options.planeTolerance, eye, options.fresnelF0, options.threads);
    cv::Mat full;
    cv::resize(blurWithinMask(small, smallFloor, sigma), full, top.size(), 0, 0, cv::INTER_LINEAR);
    return full;
  };
  const cv::Mat mirrorTop = mirrorFrom(Eigen::Vector3d::Zero());
  const cv::Mat mirrorBottom = mirrorFrom(Eigen::Vector3d(0, baseline, 0));
  const cv::Mat bottomSeen = bottomOnFloor(bottom, result.floor, result.floorHeight, baseline);

  // top - bottom ~ k (Mt - Mb) over the floor's pixels and channels. Left out: pixels far
  // brighter than the floor's median in either view (a lamp or its highlight), and differences
  // too large for a reflection (where the floor plane is not what both cameras see: an object's
  // edge, an occlusion), since a few of them would decide the least squares alone.
  const float median = floorMedian(top, result.floor);
  const float brightCap = kOutlierFactor * median;
  const float differenceCap = kDifferenceFactor * median;
  // Also left out: the floor's pixels near anything standing on it or bounding it, where the
  // two cameras see past an object's edge differently (parallax), as they do in its reflection,
  // which would correlate the two differences without any gloss.
  const int margin = static_cast<int>(std::lround(options.edgeMarginPixels * top.rows / 512.0));
  cv::Mat fitted;  // its own buffer: eroding into a copy of result.floor's header would shrink it
  if (margin > 0) {
    cv::erode(result.floor, fitted,
              cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * margin + 1, 2 * margin + 1)));
  } else {
    fitted = result.floor;
  }
  double dd = 0, dm = 0;
  for (int v = 0; v < top.rows; ++v) {
    for (int u = 0; u < top.cols; ++u) {
      if (!fitted.at<uint8_t>(v, u)) continue;
      const cv::Vec3f i = top.at<cv::Vec3f>(v, u);
      const cv::Vec3f b = bottomSeen.at<cv::Vec3f>(v, u);
      if (maxChannel(i) > brightCap || maxChannel(b) > brightCap) continue;
      const cv::Vec3f difference = i - b;
      if (std::max({std::fabs(difference[0]), std::fabs(difference[1]), std::fabs(difference[2])}) >
          differenceCap) {
        continue;
      }
      const cv::Vec3f mirrorDifference =
          mirrorTop.at<cv::Vec3f>(v, u) - mirrorBottom.at<cv::Vec3f>(v, u);
      for (int c = 0; c < 3; ++c) {
        dd += double(mirrorDifference[c]) * difference[c];
        dm += double(mirrorDifference[c]) * mirrorDifference[c];
      }
    }
  }
  const double imageSum = maskedSum(top, result.floor);
  const double mirrorSum = maskedSum(mirrorTop, result.floor);
  if (!(dm > 0) || !(imageSum > 0)) return result;
  const double k = dd / dm;
  if (!(k > 0)) return result;
  result.gain = k * options.strength;
  result.reflection = mirrorTop * result.gain;
  result.reflection.setTo(cv::Scalar::all(0), ~result.floor);
  result.reflectedShare = std::min(1.0, result.gain * mirrorSum / imageSum);
  return result;
}

cv::Mat removeReflection(const cv::Mat& image, const cv::Mat& reflection) {
  if (reflection.empty()) return image.clone();
  if (reflection.size() != image.size() || reflection.type() != image.type()) {
    throw Error("floor reflection: the reflection must match the image's size and type");
  }
  cv::Mat diffuse = image - reflection;
  return cv::max(diffuse, 0.0);
}

}  // namespace rig::shading
