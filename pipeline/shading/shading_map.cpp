// Probe grid, per-probe SH from low-resolution maps, geometry-aware blending, fallback probes.
#include "pipeline/shading/shading_map.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/parallel_for.h"
#include "pipeline/core/point_cloud.h"
#include "pipeline/shading/sh_lighting.h"

namespace rig::shading {

namespace {

bool validDepth(float d) {
  return d > 0.f && std::isfinite(d);
}

bool validNormal(const cv::Vec3f& n) {
  const float lengthSq = n.dot(n);
  return std::isfinite(lengthSq) && lengthSq > 0.25f;
}

void requireInputs(const cv::Mat& linearRgb, const cv::Mat& depth, const cv::Mat& normals) {
  envlight::requireLightInputs(linearRgb, depth);
  requireEquirect(normals, "normal map");
  if (normals.size() != depth.size()) {
    throw Error("normal map is " + std::to_string(normals.cols) + "x" +
                std::to_string(normals.rows) + " but the depth map is " +
                std::to_string(depth.cols) + "x" + std::to_string(depth.rows));
  }
  if (normals.type() != CV_32FC3) throw Error("normal map: expected three float channels");
}

void requireOptions(const ShadingOptions& o) {
  if (o.probeSpacing < 0) throw Error("shading: probe spacing must be >= 0 pixels (0 = auto)");
  if (o.probeMapHeight < 2) throw Error("shading: probe map height must be at least 2");
  if (o.lightHeight < 1) throw Error("shading: light height must be at least 1");
  if (o.projectionHeight < 2) throw Error("shading: projection height must be at least 2");
  if (!(o.probeOffset >= 0.f && o.probeOffset < 0.5f)) {
    throw Error("shading: probe offset must be in [0, 0.5) of the depth");
  }
  if (!(o.planeTolerance > 0.f)) throw Error("shading: plane tolerance must be positive");
}

struct Probe {
  Eigen::Vector3f point = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  bool valid = false;
};

// The pixel of a probe cell nearest its centre with depth and normal.
Probe findProbe(const cv::Mat& points, const cv::Mat& depth, const cv::Mat& normals, int u0, int v0,
                int spacing) {
  const int u1 = std::min(depth.cols, u0 + spacing);
  const int v1 = std::min(depth.rows, v0 + spacing);
  const float cu = 0.5f * (u0 + u1 - 1);
  const float cv = 0.5f * (v0 + v1 - 1);
  Probe best;
  float bestDistance = 1e30f;
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      if (!validDepth(depth.at<float>(v, u))) continue;
      const cv::Vec3f& n = normals.at<cv::Vec3f>(v, u);
      if (!validNormal(n)) continue;
      const float distance = (u - cu) * (u - cu) + (v - cv) * (v - cv);
      if (distance >= bestDistance) continue;
      bestDistance = distance;
      const cv::Vec3f& p = points.at<cv::Vec3f>(v, u);
      best.point = Eigen::Vector3f(p[0], p[1], p[2]);
      best.normal = Eigen::Vector3f(n[0], n[1], n[2]).normalized();
      best.valid = true;
    }
  }
  return best;
}

}  // namespace

envlight::NearFieldLight blockAveragedLight(const cv::Mat& linearRgb, const cv::Mat& depth,
                                            int lightHeight, const envlight::CloudOptions& cloud) {
  envlight::requireLightInputs(linearRgb, depth);
  int factor = std::max(1, depth.rows / std::max(1, lightHeight));
  while (depth.rows % factor != 0) --factor;
  if (factor == 1) return envlight::NearFieldLight(linearRgb, depth, cloud);
  const int h = depth.rows / factor;
  const int w = depth.cols / factor;
  cv::Mat colour(h, w, CV_32FC3, cv::Scalar::all(0));
  cv::Mat blockDepth(h, w, CV_32FC1, cv::Scalar::all(0));
  for (int bv = 0; bv < h; ++bv) {
    for (int bu = 0; bu < w; ++bu) {
      double depthSum = 0;
      cv::Vec3d colourSum(0, 0, 0);
      int count = 0;
      for (int v = bv * factor; v < (bv + 1) * factor; ++v) {
        const float* d = depth.ptr<float>(v);
        const auto* c = linearRgb.ptr<cv::Vec3f>(v);
        for (int u = bu * factor; u < (bu + 1) * factor; ++u) {
          if (!validDepth(d[u])) continue;
          depthSum += d[u];
          colourSum += cv::Vec3d(c[u]);
          ++count;
        }
      }
      if (count == 0) continue;
      blockDepth.at<float>(bv, bu) = static_cast<float>(depthSum / count);
      colour.at<cv::Vec3f>(bv, bu) = cv::Vec3f(colourSum / count);
    }
  }
  return envlight::NearFieldLight(colour, blockDepth, cloud);
}

Eigen::Vector3d probePoint(const envlight::NearFieldLight& light, const Eigen::Vector3f& point,
                           const Eigen::Vector3f& normal, float offset) {
  const cv::Mat& lightDepth = light.depth();
  const Equirect grid = Equirect::of(lightDepth);
  // The same test as NearFieldLight::requireProbePoint, without the exception.
  const auto surfaceDepth = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d pixel = grid.pixel(p);
    int u = static_cast<int>(std::lround(pixel.x())) % grid.width;
    if (u < 0) u += grid.width;
    const int v = std::clamp(static_cast<int>(std::lround(pixel.y())), 0, grid.height - 1);
    const float d = lightDepth.at<float>(v, u);
    return validDepth(d) ? static_cast<double>(d) : 0.0;
  };
  const Eigen::Vector3d x = point.cast<double>();
  const double distance = x.norm();
  if (!(distance > 0.0)) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d lifted = x + (offset * distance) * normal.cast<double>();
  const double liftedSurface = surfaceDepth(lifted);
  if (liftedSurface == 0.0 || lifted.norm() < liftedSurface) return lifted;
  const double ownSurface = surfaceDepth(x);
  const double radius = (ownSurface > 0.0 ? std::min(distance, ownSurface) : distance) *
                        (1.0 - std::max(offset, 1e-3f));
  return x * (radius / distance);
}

cv::Mat shadingMap(const cv::Mat& linearRgb, const cv::Mat& depth, const cv::Mat& normals,
                   const ShadingOptions& options, ShadingStats* stats) {
  requireInputs(linearRgb, depth, normals);
  requireOptions(options);
  const envlight::NearFieldLight light =
      blockAveragedLight(linearRgb, depth, options.lightHeight, options.light);
  const cv::Mat points = pointMapFromDepth(depth);
  const int w = depth.cols;
  const int h = depth.rows;
  const int spacing = options.probeSpacing > 0 ? options.probeSpacing : std::max(2, h / 32);
  const int gw = (w + spacing - 1) / spacing;
  const int gh = (h + spacing - 1) / spacing;
  const cv::Size mapSize(2 * options.probeMapHeight, options.probeMapHeight);
  const int projectionHeight = std::min(options.probeMapHeight, options.projectionHeight);
  const ShProjector projector(cv::Size(2 * projectionHeight, projectionHeight));
  const auto project = [&](const cv::Mat& map) {
    if (map.rows == projectionHeight) return projector.project(map);
    thread_local cv::Mat small;
    cv::resize(map, small, projector.mapSize(), 0, 0, cv::INTER_AREA);
    return projector.project(small);
  };
  const int threads = std::max(1, options.threads);

  std::vector<Probe> probes(static_cast<size_t>(gw) * gh);
  std::vector<ShRadiance> radiance(probes.size());
  parallelRanges(static_cast<int>(probes.size()), threads, 16, [&](int begin, int end) {
    thread_local cv::Mat map;
    for (int k = begin; k < end; ++k) {
      Probe& probe = probes[k];
      probe = findProbe(points, depth, normals, (k % gw) * spacing, (k / gw) * spacing, spacing);
      if (!probe.valid) continue;
      light.illuminationMap(probePoint(light, probe.point, probe.normal, options.probeOffset),
                            mapSize, map);
      radiance[k] = project(map);
    }
  });

  cv::Mat shading(depth.size(), CV_32FC3, cv::Scalar::all(0));
  // Pixels that no surrounding probe represents, by row, filled in a second pass.
  std::vector<std::vector<int>> fallbackColumns(h);
  const float invTolerance = 1.f / options.planeTolerance;
  parallelRanges(h, threads, 8, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      const float* d = depth.ptr<float>(v);
      const auto* n = normals.ptr<cv::Vec3f>(v);
      const auto* p = points.ptr<cv::Vec3f>(v);
      auto* out = shading.ptr<cv::Vec3f>(v);
      // Probe rows above and below: probe centres sit at cell centres.
      const float gy = (v + 0.5f) / spacing - 0.5f;
      const int gy0 = std::clamp(static_cast<int>(std::floor(gy)), 0, gh - 1);
      const int gy1 = std::min(gy0 + 1, gh - 1);
      const float fy = std::clamp(gy - gy0, 0.f, 1.f);
      for (int u = 0; u < w; ++u) {
        if (!validDepth(d[u]) || !validNormal(n[u])) continue;
        const Eigen::Vector3f normal = Eigen::Vector3f(n[u][0], n[u][1], n[u][2]).normalized();
        const Eigen::Vector3f x(p[u][0], p[u][1], p[u][2]);
        const float gx = (u + 0.5f) / spacing - 0.5f;
        const int gxFloor = static_cast<int>(std::floor(gx));
        const float fx = gx - gxFloor;
        const int gx0 = (gxFloor + gw) % gw;
        const int gx1 = (gxFloor + 1) % gw;
        const int neighbour[4] = {gy0 * gw + gx0, gy0 * gw + gx1, gy1 * gw + gx0, gy1 * gw + gx1};
        // Spatial weights never reach 0, so a pixel beside one probe can still fall back on the
        // others when that one is on another surface.
        const float wx[2] = {1.f - 0.9f * fx, 0.1f + 0.9f * fx};
        const float wy[2] = {1.f - 0.9f * fy, 0.1f + 0.9f * fy};
        float weight[4];
        float weightSum = 0.f;
        float bestPlane = 0.f;
        for (int q = 0; q < 4; ++q) {
          const Probe& probe = probes[neighbour[q]];
          weight[q] = 0.f;
          if (!probe.valid) continue;
          const float planeDistance = std::fabs(probe.normal.dot(x - probe.point));
          const float relative = planeDistance * invTolerance / d[u];
          const float plane = std::exp(-relative * relative);
          bestPlane = std::max(bestPlane, plane);
          weight[q] = wx[q & 1] * wy[q >> 1] * plane;
          weightSum += weight[q];
        }
        if (bestPlane < options.fallbackWeight || !(weightSum > 0.f)) {
          fallbackColumns[v].push_back(u);
          continue;
        }
        ShRadiance blend;
        for (int q = 0; q < 4; ++q) {
          if (weight[q] == 0.f) continue;
          const float share = weight[q] / weightSum;
          const auto& c = radiance[neighbour[q]].c;
          for (int k = 0; k < 27; ++k) blend.c[k] += share * c[k];
        }
        const Eigen::Vector3f s = shShading(blend, normal);
        out[u] = cv::Vec3f(s.x(), s.y(), s.z());
      }
    }
  });

  // Fallback pixels (along depth edges, on small objects) share one probe per fine cell of
  // fallbackCell pixels: its SH, evaluated at each pixel's own normal.
  const int cell = options.fallbackCell > 0 ? options.fallbackCell : std::max(1, spacing / 2);
  const int cellsPerRow = (w + cell - 1) / cell;
  std::vector<std::pair<int, cv::Point>> fallback;  // (fine cell, pixel), grouped by cell
  for (int v = 0; v < h; ++v) {
    for (int u : fallbackColumns[v])
      fallback.emplace_back((v / cell) * cellsPerRow + u / cell, cv::Point(u, v));
  }
  std::stable_sort(fallback.begin(), fallback.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<size_t> groupStart;
  for (size_t i = 0; i < fallback.size(); ++i) {
    if (i == 0 || fallback[i].first != fallback[i - 1].first) groupStart.push_back(i);
  }
  groupStart.push_back(fallback.size());
  const auto normalAt = [&](cv::Point at) {
    const cv::Vec3f& n = normals.at<cv::Vec3f>(at);
    return Eigen::Vector3f(Eigen::Vector3f(n[0], n[1], n[2]).normalized());
  };
  const int groups = static_cast<int>(groupStart.size()) - 1;
  parallelRanges(groups, threads, 8, [&](int begin, int end) {
    thread_local cv::Mat map;
    for (int g = begin; g < end; ++g) {
      // The group's pixel nearest its cell centre carries the probe.
      const int key = fallback[groupStart[g]].first;
      const float cu = (key % cellsPerRow) * cell + 0.5f * (cell - 1);
      const float cv = (key / cellsPerRow) * cell + 0.5f * (cell - 1);
      cv::Point best = fallback[groupStart[g]].second;
      float bestDistance = 1e30f;
      for (size_t i = groupStart[g]; i < groupStart[g + 1]; ++i) {
        const cv::Point at = fallback[i].second;
        const float distance = (at.x - cu) * (at.x - cu) + (at.y - cv) * (at.y - cv);
        if (distance < bestDistance) {
          bestDistance = distance;
          best = at;
        }
      }
      const cv::Vec3f& p = points.at<cv::Vec3f>(best);
      light.illuminationMap(
          probePoint(light, Eigen::Vector3f(p[0], p[1], p[2]), normalAt(best), options.probeOffset),
          mapSize, map);
      const ShRadiance sh = project(map);
      for (size_t i = groupStart[g]; i < groupStart[g + 1]; ++i) {
        const cv::Point at = fallback[i].second;
        const Eigen::Vector3f s = shShading(sh, normalAt(at));
        shading.at<cv::Vec3f>(at) = cv::Vec3f(s.x(), s.y(), s.z());
      }
    }
  });

  if (stats != nullptr) {
    stats->probes = static_cast<int>(
        std::count_if(probes.begin(), probes.end(), [](const Probe& p) { return p.valid; }));
    stats->fallbackPixels = static_cast<int>(fallback.size());
    stats->fallbackProbes = groups;
    stats->lightCount = static_cast<int>(light.lightCount());
    stats->sheetLights = static_cast<int>(light.sheetLightCount());
  }
  return shading;
}

}  // namespace rig::shading
