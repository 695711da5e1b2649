// The near-field light as flat arrays, and the per-map reprojection + z-buffer + fill.
#include "pipeline/envlight/near_field_light.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "pipeline/core/error.h"
#include "pipeline/core/short_number.h"
#include "pipeline/envlight/fast_angles.h"
#include "pipeline/envlight/nearest_fill.h"

namespace rig::envlight {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Lights closer than this to the map point have no usable direction.
constexpr float kMinLightDistanceSq = 1e-12f;

// At most this many lights per edge: with all four neighbours of every pixel an edge, the light
// index (32 bits, kNoTexel reserved, signed in nearestLightIndex) stays far from overflowing.
constexpr int kMaxSheetLightsPerEdge = 16;

void requireCloudOptions(const CloudOptions& cloud) {
  if (cloud.sheetLightsPerEdge < 0 || cloud.sheetLightsPerEdge > kMaxSheetLightsPerEdge) {
    throw Error("occlusion sheet: " + std::to_string(cloud.sheetLightsPerEdge) +
                " lights per edge, expected 0.." + std::to_string(kMaxSheetLightsPerEdge));
  }
  if (!(cloud.sheetDepthRatio > 1.f) || !std::isfinite(cloud.sheetDepthRatio)) {
    throw Error("occlusion sheet: depth ratio " + shortNumber(cloud.sheetDepthRatio) +
                " is not a finite number above 1");
  }
  if (!(cloud.sheetMaxRayAngleDegrees > 0.f && cloud.sheetMaxRayAngleDegrees <= 90.f)) {
    throw Error("occlusion sheet: angle to the ray " + shortNumber(cloud.sheetMaxRayAngleDegrees) +
                " is not in (0, 90] degrees");
  }
}

enum class Neighbour { Right, Down, DownRight, DownLeft };

// Calls visit(which, a, b, depthA, depthB) once per pair of neighbouring capture pixels that
// both have a light (a, b: their light indices): each pixel with its right and lower neighbour,
// with `diagonals` also its two lower diagonal ones, in that order. Columns wrap at the seam,
// whose two sides are neighbours on the sphere.
template <class Visit>
void forEachNeighbourPair(const cv::Mat& depth, const std::vector<uint32_t>& lightAt,
                          bool diagonals, Visit&& visit) {
  const int w = depth.cols;
  const int h = depth.rows;
  for (int v = 0; v < h; ++v) {
    const float* d = depth.ptr<float>(v);
    const float* below = v + 1 < h ? depth.ptr<float>(v + 1) : nullptr;
    const uint32_t* row = lightAt.data() + static_cast<size_t>(v) * w;
    const uint32_t* rowBelow = below ? row + w : nullptr;
    for (int u = 0; u < w; ++u) {
      const uint32_t a = row[u];
      if (a == kNoTexel) continue;
      const auto offer = [&](Neighbour which, uint32_t b, float depthB) {
        if (b != kNoTexel) visit(which, a, b, d[u], depthB);
      };
      const int right = u + 1 < w ? u + 1 : 0;
      offer(Neighbour::Right, row[right], d[right]);
      if (!below) continue;
      offer(Neighbour::Down, rowBelow[u], below[u]);
      if (!diagonals) continue;
      const int left = u > 0 ? u - 1 : w - 1;
      offer(Neighbour::DownRight, rowBelow[right], below[right]);
      offer(Neighbour::DownLeft, rowBelow[left], below[left]);
    }
  }
}

std::string formatPoint(const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return text;
}

void requireMapSize(cv::Size size) {
  if (size.width <= 0 || size.height <= 0 || size.width != 2 * size.height || size.width > 0xFFFF) {
    throw Error("illumination map size " + std::to_string(size.width) + "x" +
                std::to_string(size.height) +
                " is not an equirect size (width must be twice the height, at most 65535)");
  }
}

// The z-buffer, one 64-bit key per texel: squared distance (float bits) above the light index.
// Non-negative floats order like their bit patterns, so the nearest light is the smallest key,
// and distance and owner share one memory access. Empty is all ones (low half = kNoTexel).
// Kept per thread and reused, so a map costs no allocation or page faults after the first.
struct ZBuffer {
  static constexpr uint64_t kEmpty = ~uint64_t{0};
  std::vector<uint64_t> key;
  std::vector<uint8_t> splatted;  // texel holds a splat rather than a direct landing
  std::vector<float> splatOffsetSq;

  static uint64_t makeKey(float distanceSq, uint32_t light) {
    uint32_t bits;
    std::memcpy(&bits, &distanceSq, sizeof bits);
    return (static_cast<uint64_t>(bits) << 32) | light;
  }
  static float distanceOf(uint64_t k) {
    const uint32_t bits = static_cast<uint32_t>(k >> 32);
    float d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }

  void reset(int w, int h) { key.assign(static_cast<size_t>(w) * h, kEmpty); }
  void offer(int32_t t, float d, uint32_t light) {
    const uint64_t k = makeKey(d, light);
    if (k < key[t]) key[t] = k;
  }
  // offsetSq: squared distance in texels from the splat's centre to this texel.
  void offerSplat(int32_t t, float d, float offsetSq, uint32_t light) {
    // "Clearly nearer" = at most 90 % of the distance: a different, foreground surface.
    constexpr float kForegroundRatioSq = 0.81f;
    const float held = distanceOf(key[t]);
    bool wins = key[t] == kEmpty || d < kForegroundRatioSq * held;
    // Splats of one surface (similar distance) share texels by closeness of their centres,
    // which keeps their union a Voronoi-like partition instead of favouring the nearer side.
    if (!wins && splatted[t] && kForegroundRatioSq * d < held) wins = offsetSq < splatOffsetSq[t];
    if (wins) {
      key[t] = makeKey(d, light);
      splatted[t] = 1;
      splatOffsetSq[t] = offsetSq;
    }
  }
};

// A light whose footprint seen from the map point spans more than one texel.
struct Splat {
  uint32_t light;
  float column, row;  // continuous texel coordinates of its centre
  float distanceSq;
  float rows, columns;  // footprint in texels
};

int wrapColumn(int column, int width) {
  column %= width;
  return column < 0 ? column + width : column;
}

}  // namespace

void requireLightInputs(const cv::Mat& linearRgb, const cv::Mat& depth) {
  requireEquirect(linearRgb, "top image");
  requireEquirect(depth, "depth map");
  if (linearRgb.size() != depth.size()) {
    throw Error("top image is " + std::to_string(linearRgb.cols) + "x" +
                std::to_string(linearRgb.rows) + " but the depth map is " +
                std::to_string(depth.cols) + "x" + std::to_string(depth.rows));
  }
  if (linearRgb.type() != CV_32FC3) throw Error("top image: expected linear float RGB");
  if (depth.type() != CV_32FC1) throw Error("depth map: expected one float channel");
}

NearFieldLight::NearFieldLight(const cv::Mat& linearRgb, const cv::Mat& depth,
                               const CloudOptions& cloud)
    : capture_(Equirect::of(depth)) {
  requireLightInputs(linearRgb, depth);
  requireCloudOptions(cloud);
  depth_ = depth.clone();
  const int w = depth.cols;
  const int h = depth.rows;
  std::vector<double> sinLon(w), cosLon(w);
  for (int u = 0; u < w; ++u) {
    sinLon[u] = std::sin(capture_.longitude(u));
    cosLon[u] = std::cos(capture_.longitude(u));
  }
  const double rowAngle = kPi / h;
  const double columnAngle = 2.0 * kPi / w;
  const size_t reserve = static_cast<size_t>(w) * h;
  for (auto* a : {&x_, &y_, &z_, &extentV_, &extentH_}) a->reserve(reserve);
  colors_.reserve(reserve);
  for (int v = 0; v < h; ++v) {
    const double lat = capture_.latitude(v);
    const double sinLat = std::sin(lat);
    const double cosLat = std::cos(lat);
    const float* d = depth_.ptr<float>(v);
    const auto* c = linearRgb.ptr<cv::Vec3f>(v);
    for (int u = 0; u < w; ++u) {
      if (!(d[u] > 0.f) || !std::isfinite(d[u])) continue;
      x_.push_back(static_cast<float>(d[u] * cosLat * sinLon[u]));
      y_.push_back(static_cast<float>(d[u] * sinLat));
      z_.push_back(static_cast<float>(d[u] * cosLat * cosLon[u]));
      // A light of NaN or negative radiance would poison every map it wins a texel of.
      const auto clean = [](float value) {
        return std::isfinite(value) && value > 0.f ? value : 0.f;
      };
      colors_.emplace_back(clean(c[u][0]), clean(c[u][1]), clean(c[u][2]));
      extentV_.push_back(static_cast<float>(d[u] * rowAngle));
      extentH_.push_back(static_cast<float>(d[u] * columnAngle * cosLat));
    }
  }
  if (x_.empty()) throw Error("depth map: no valid depth (all pixels are 0, NaN or inf)");
  captureLights_ = x_.size();
  const std::vector<uint32_t> lightAt = captureLightOfPixel();
  linkSurfaceNeighbours(lightAt);
  if (cloud.sheetLightsPerEdge > 0) addOcclusionSheet(cloud, lightAt);
}

std::vector<uint32_t> NearFieldLight::captureLightOfPixel() const {
  const int w = depth_.cols;
  const int h = depth_.rows;
  std::vector<uint32_t> lightAt(static_cast<size_t>(w) * h, kNoTexel);
  uint32_t next = 0;
  for (int v = 0; v < h; ++v) {
    const float* d = depth_.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      if (d[u] > 0.f && std::isfinite(d[u])) lightAt[static_cast<size_t>(v) * w + u] = next++;
    }
  }
  return lightAt;
}

void NearFieldLight::addOcclusionSheet(const CloudOptions& cloud,
                                       const std::vector<uint32_t>& lightAt) {
  const float ratio = cloud.sheetDepthRatio;
  const int perEdge = cloud.sheetLightsPerEdge;
  const float minCos = static_cast<float>(std::cos(cloud.sheetMaxRayAngleDegrees * kPi / 180.0));
  const auto addSheet = [&](Neighbour, uint32_t a, uint32_t b, float depthA, float depthB) {
    if (depthA <= ratio * depthB && depthB <= ratio * depthA) return;
    const Eigen::Vector3f pa(x_[a], y_[a], z_[a]), pb(x_[b], y_[b], z_[b]);
    const Eigen::Vector3f step = pb - pa;
    if (std::abs(step.dot(pa)) < minCos * step.norm() * pa.norm()) return;
    cv::Vec3f colour;
    for (int c = 0; c < 3; ++c) colour[c] = std::min(colors_[a][c], colors_[b][c]);
    for (int k = 1; k <= perEdge; ++k) {
      const float t = static_cast<float>(k) / static_cast<float>(perEdge + 1);
      x_.push_back(x_[a] + t * (x_[b] - x_[a]));
      y_.push_back(y_[a] + t * (y_[b] - y_[a]));
      z_.push_back(z_[a] + t * (z_[b] - z_[a]));
      colors_.push_back(colour);
      extentV_.push_back(0.f);
      extentH_.push_back(0.f);
    }
  };
  // Diagonals too: an edge running diagonally through the grid would otherwise leave gaps.
  forEachNeighbourPair(depth_, lightAt, true, addSheet);
  // Sheet lights are not capture pixels: no surface neighbours, so they never splat.
  rightOf_.resize(x_.size(), kNoTexel);
  downOf_.resize(x_.size(), kNoTexel);
}

void NearFieldLight::linkSurfaceNeighbours(const std::vector<uint32_t>& lightAt) {
  // Neighbours whose depths differ by more than this are taken to be on different surfaces
  // (an occlusion edge), so no splat stretches across the gap between them.
  constexpr float kSameSurfaceRatio = 1.1f;
  rightOf_.assign(x_.size(), kNoTexel);
  downOf_.assign(x_.size(), kNoTexel);
  forEachNeighbourPair(
      depth_, lightAt, false,
      [&](Neighbour which, uint32_t a, uint32_t b, float depthA, float depthB) {
        if (depthA > kSameSurfaceRatio * depthB || depthB > kSameSurfaceRatio * depthA) {
          return;
        }
        (which == Neighbour::Right ? rightOf_ : downOf_)[a] = b;
      });
}

void NearFieldLight::requireProbePoint(const Eigen::Vector3d& at,
                                       double minDistanceFromCamera) const {
  if (!at.allFinite()) throw Error("point " + formatPoint(at) + " is not finite");
  const double distance = at.norm();
  if (distance < minDistanceFromCamera || distance == 0.0) {
    if (minDistanceFromCamera > 0.0) {
      throw Error("point " + formatPoint(at) +
                  " is at the camera centre, where the illumination map is the top image itself");
    }
    return;
  }
  const Eigen::Vector2d pixel = capture_.pixel(at);
  const int u = wrapColumn(static_cast<int>(std::lround(pixel.x())), capture_.width);
  const int v = std::clamp(static_cast<int>(std::lround(pixel.y())), 0, capture_.height - 1);
  const float sceneDepth = depth_.at<float>(v, u);
  // Where the depth is unknown there is no evidence of a wall, so the point is accepted.
  if (sceneDepth > 0.f && std::isfinite(sceneDepth) && distance >= sceneDepth) {
    char text[160];
    std::snprintf(text, sizeof text,
                  " is inside the scene geometry: %.3f m from the camera, but the scene in that "
                  "direction is %.3f m away",
                  distance, static_cast<double>(sceneDepth));
    throw Error("point " + formatPoint(at) + text);
  }
}

const std::vector<uint64_t>& NearFieldLight::shownLights(const Eigen::Vector3d& at, cv::Size size,
                                                         const MapOptions& options) const {
  requireMapSize(size);
  requireProbePoint(at, 0.0);
  thread_local ZBuffer zbuffer;
  const int w = size.width;
  const int h = size.height;
  zbuffer.reset(w, h);
  const float ax = static_cast<float>(at.x());
  const float ay = static_cast<float>(at.y());
  const float az = static_cast<float>(at.z());
  const float columnsPerRadian = static_cast<float>(w / (2.0 * kPi));
  const float rowsPerRadian = static_cast<float>(h / kPi);
  const float texelRowAngle = static_cast<float>(kPi / h);
  const float texelColumnAngle = static_cast<float>(2.0 * kPi / w);
  const int maxSplat = std::max(1, options.maxSplatTexels);

  // Blocks: a branch-free, vectorisable pass computes where each light lands (texel, squared
  // distance; for splats also the continuous position), then a scalar pass scatters into the
  // z-buffer. Both walk the light arrays in order.
  constexpr size_t kBlock = 512;
  alignas(64) float landColumn[kBlock], landRow[kBlock], landDistanceSq[kBlock],
      landHorizontal[kBlock];
  alignas(64) int32_t landTexel[kBlock];
  const float inf = std::numeric_limits<float>::infinity();
  const auto land = [&](size_t start, size_t n) {
    const float* px = x_.data() + start;
    const float* py = y_.data() + start;
    const float* pz = z_.data() + start;
    for (size_t k = 0; k < n; ++k) {
      const float dx = px[k] - ax;
      const float dy = py[k] - ay;
      const float dz = pz[k] - az;
      const float horizontalSq = dx * dx + dz * dz;
      const float horizontal = std::sqrt(horizontalSq);
      const float column = (fastAtan2(dx, dz) + kPiF) * columnsPerRadian;
      const float row = (fastLatitude(dy, horizontal) + 0.5f * kPiF) * rowsPerRadian;
      // Truncation is floor here: both are >= 0. atan2 = +pi lands on column W, i.e. column 0.
      int32_t c = static_cast<int32_t>(column);
      c = c >= w ? c - w : c;
      int32_t r = static_cast<int32_t>(row);
      r = r < h ? r : h - 1;
      landTexel[k] = r * w + c;
      const float distanceSq = horizontalSq + dy * dy;
      // A light on the map point has no direction: infinitely far, it never wins a texel.
      landDistanceSq[k] = distanceSq > kMinLightDistanceSq ? distanceSq : inf;
      landColumn[k] = column;
      landRow[k] = row;
      landHorizontal[k] = horizontal;
    }
  };
  // With splats on, the lights whose footprint exceeds a texel are noted during the direct
  // pass (footprints computed in a second vectorisable loop) and splatted afterwards.
  alignas(64) float footRows[kBlock], footColumns[kBlock];
  const float inverseRowAngle = 1.f / texelRowAngle;
  const float inverseColumnAngle = 1.f / texelColumnAngle;
  thread_local std::vector<Splat> splats;
  // With splats, every light's landing is kept so a light can see where its capture
  // neighbours landed: the footprint of its pixel, foreshortening included.
  thread_local std::vector<float> allColumn, allRow;
  splats.clear();
  const size_t count = x_.size();
  if (options.splat) {
    allColumn.resize(count);
    allRow.resize(count);
  }
  for (size_t start = 0; start < count; start += kBlock) {
    const size_t n = std::min(kBlock, count - start);
    land(start, n);
    for (size_t k = 0; k < n; ++k) {
      if (landDistanceSq[k] == inf) continue;
      zbuffer.offer(landTexel[k], landDistanceSq[k], static_cast<uint32_t>(start + k));
    }
    if (!options.splat) continue;
    std::copy(landColumn, landColumn + n, allColumn.data() + start);
    std::copy(landRow, landRow + n, allRow.data() + start);
    // Footprint of the light's source pixel seen from the map point, in texels, as if the pixel
    // faced the camera: the fallback where a capture neighbour is missing.
    const float* extentV = extentV_.data() + start;
    const float* extentH = extentH_.data() + start;
    for (size_t k = 0; k < n; ++k) {
      footRows[k] = extentV[k] * inverseRowAngle / std::sqrt(landDistanceSq[k]);
      const float horizontal = landHorizontal[k] > 1e-6f ? landHorizontal[k] : 1e-6f;
      footColumns[k] = extentH[k] * inverseColumnAngle / horizontal;
    }
    for (size_t k = 0; k < n && start + k < captureLights_; ++k) {
      if (landDistanceSq[k] != inf) {
        splats.push_back({static_cast<uint32_t>(start + k), landColumn[k], landRow[k],
                          landDistanceSq[k], footRows[k], footColumns[k]});
      }
    }
  }

  // Splats go second and only fill around the direct landings: a texel some light landed in
  // keeps it unless the splat is clearly nearer (a foreground surface seen through the gaps
  // of its own magnified sampling). Letting overlapping footprints fight by distance alone
  // would shift every slanted wall towards its nearer side.
  if (options.splat) {
    zbuffer.splatted.assign(zbuffer.key.size(), 0);
    zbuffer.splatOffsetSq.resize(zbuffer.key.size());
    const float halfTurn = 0.5f * static_cast<float>(w);
    for (Splat& sp : splats) {
      // Where the right and lower capture neighbours landed (same surface only): the pixel's
      // footprint spans the parallelogram of those two steps, centred on the light.
      const uint32_t right = rightOf_[sp.light];
      const uint32_t down = downOf_[sp.light];
      if (right != kNoTexel && down != kNoTexel) {
        float rightColumn = allColumn[right] - sp.column;
        float downColumn = allColumn[down] - sp.column;
        rightColumn += rightColumn > halfTurn ? -w : (rightColumn < -halfTurn ? w : 0.f);
        downColumn += downColumn > halfTurn ? -w : (downColumn < -halfTurn ? w : 0.f);
        const float rightRow = allRow[right] - sp.row;
        const float downRow = allRow[down] - sp.row;
        sp.columns = std::fabs(rightColumn) + std::fabs(downColumn);
        sp.rows = std::fabs(rightRow) + std::fabs(downRow);
      }
      if (!(sp.rows > 1.f || sp.columns > 1.f)) continue;
      const int rowSpan = std::min(maxSplat, std::max(1, static_cast<int>(std::ceil(sp.rows))));
      const int columnSpan =
          std::min(maxSplat, std::max(1, static_cast<int>(std::ceil(sp.columns))));
      const int row0 = static_cast<int>(std::floor(sp.row - 0.5f * (rowSpan - 1)));
      const int column0 = static_cast<int>(std::floor(sp.column - 0.5f * (columnSpan - 1)));
      for (int dr = 0; dr < rowSpan; ++dr) {
        const int rr = row0 + dr;
        if (rr < 0 || rr >= h) continue;
        const float offsetRow = rr + 0.5f - sp.row;
        for (int dc = 0; dc < columnSpan; ++dc) {
          const float offsetColumn = column0 + dc + 0.5f - sp.column;
          zbuffer.offerSplat(rr * w + wrapColumn(column0 + dc, w), sp.distanceSq,
                             offsetRow * offsetRow + offsetColumn * offsetColumn, sp.light);
        }
      }
    }
  }

  // Every texel has a nearest filled one unless no light lies away from the map point (a scene
  // collapsed onto it); those texels stay kNoTexel and show no light (black).
  fillFromNearest(zbuffer.key, w, h);
  return zbuffer.key;
}

cv::Mat NearFieldLight::nearestLightIndex(const Eigen::Vector3d& at, cv::Size size,
                                          const MapOptions& options) const {
  const std::vector<uint64_t>& shown = shownLights(at, size, options);
  cv::Mat index(size, CV_32S);
  auto* out = index.ptr<int32_t>();
  for (size_t t = 0; t < shown.size(); ++t) {
    const uint32_t light = static_cast<uint32_t>(shown[t]);
    out[t] = light == kNoTexel ? -1 : static_cast<int32_t>(light);
  }
  return index;
}

cv::Mat NearFieldLight::illuminationMap(const Eigen::Vector3d& at, cv::Size size,
                                        const MapOptions& options) const {
  cv::Mat map;
  illuminationMap(at, size, map, options);
  return map;
}

void NearFieldLight::illuminationMap(const Eigen::Vector3d& at, cv::Size size, cv::Mat& map,
                                     const MapOptions& options) const {
  const std::vector<uint64_t>& shown = shownLights(at, size, options);
  if (!map.isContinuous()) map.release();  // the texels are written as one run
  map.create(size, CV_32FC3);
  auto* out = map.ptr<cv::Vec3f>();
  for (size_t t = 0; t < shown.size(); ++t) {
    const uint32_t i = static_cast<uint32_t>(shown[t]);
    out[t] = i == kNoTexel ? cv::Vec3f(0.f, 0.f, 0.f) : colors_[i];
  }
}

}  // namespace rig::envlight
