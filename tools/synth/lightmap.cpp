// Light maps: texel layout, direct light with shadow rays, indirect light by fixed gathering.
#include "tools/synth/lightmap.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/parallel_for.h"
#include "tools/synth/noise.h"
#include "tools/synth/sunlight.h"

namespace rig::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRayOffset = 1e-4;  // metres off the surface, against self-intersection

double radicalInverse(uint32_t bits) {
  bits = (bits << 16) | (bits >> 16);
  bits = ((bits & 0x55555555U) << 1) | ((bits & 0xAAAAAAAAU) >> 1);
  bits = ((bits & 0x33333333U) << 2) | ((bits & 0xCCCCCCCCU) >> 2);
  bits = ((bits & 0x0F0F0F0FU) << 4) | ((bits & 0xF0F0F0F0U) >> 4);
  bits = ((bits & 0x00FF00FFU) << 8) | ((bits & 0xFF00FF00U) >> 8);
  return bits * (1.0 / 4294967296.0);
}

// Cosine-weighted directions (z up) from a Hammersley set: the same for every texel, so the
// gathered light is a smooth function of position (no per-texel noise).
std::vector<Eigen::Vector3d> gatherDirections(int count) {
  std::vector<Eigen::Vector3d> directions;
  directions.reserve(count);
  for (int k = 0; k < count; ++k) {
    const double u1 = (k + 0.5) / count, u2 = radicalInverse(static_cast<uint32_t>(k));
    const double r = std::sqrt(u1), phi = 2.0 * kPi * u2;
    directions.emplace_back(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1 - u1)));
  }
  return directions;
}

bool isShell(const Primitive& p) {
  return p.object == 0;
}

Eigen::Matrix3d tangentFrame(const Primitive& p, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d hint =
      std::fabs(p.rotation.col(0).dot(normal)) < 0.9 ? p.rotation.col(0) : p.rotation.col(1);
  return frameFromNormal(normal, hint);
}

}  // namespace

Eigen::Vector3d surfaceAlbedo(const Scene& scene, const Hit& hit, double footprint) {
  const Primitive& p = scene.primitives[hit.primitive];
  if (p.emits()) return Eigen::Vector3d::Ones();
  const Material& m = scene.materials[p.material];
  if (m.pattern == Pattern::Board) return albedo(m, hit.localPoint, hit.st, footprint);
  if (p.shape == Shape::Quad) {
    // Shell quads use coordinates anchored at the world origin, so patterns continue across
    // the seams of an L-shaped floor and between coplanar quads.
    const Eigen::Vector3d rotated = p.rotation.transpose() * hit.point;
    return albedo(m, hit.point, rotated.head<2>(), footprint);
  }
  // Solid patterns (wood grain) run along the longest side of the piece.
  Eigen::Vector3d solid = hit.localPoint;
  int longest = 0;
  p.half.maxCoeff(&longest);
  if (p.shape == Shape::Box && longest != 0) std::swap(solid[0], solid[longest]);
  const Eigen::Vector2d face = hit.st.cwiseProduct(p.patchSize(hit.patch));
  return albedo(m, solid + p.centre * 0.37, face, footprint);
}

LightMap::LightMap(const Scene& scene, const LightMapSettings& settings) : scene_(scene) {
  fine_ = layOut(settings.roomTexel, settings.objectTexel);
  coarse_ = layOut(settings.roomTexel * settings.indirectCoarsening,
                   settings.objectTexel * settings.indirectCoarsening);
  const int n = static_cast<int>(fine_.point.size());
  albedo_.assign(n, Eigen::Vector3f::Zero());
  direct_.assign(n, Eigen::Vector3f::Zero());
  parallelFor(n, settings.threads, 64, [&](int i) {
    Hit at;
    at.primitive = fine_.primitive[i];
    const Primitive& p = scene_.primitives[at.primitive];
    at.point = fine_.point[i];
    at.localPoint = p.rotation.transpose() * (at.point - p.centre);
    at.patch = fine_.patch[i];
    at.st = fine_.st[i];
    // The gather reads albedo per texel, so it is band-limited to the texel size.
    const double texel = isShell(p) ? settings.roomTexel : settings.objectTexel;
    albedo_[i] = surfaceAlbedo(scene_, at, texel).cast<float>();
    direct_[i] = directAt(fine_.point[i], fine_.normal[i], settings.lightSamplesPerAxis);
  });
  if (scene_.sun) addSun(settings.threads);
  const int m = static_cast<int>(coarse_.point.size());
  indirect_.assign(m, Eigen::Vector3f::Zero());
  const std::vector<Eigen::Vector3d> directions = gatherDirections(settings.gatherDirections);
  std::vector<Eigen::Vector3f> previous, next(m);
  for (int bounce = 0; bounce < settings.bounces; ++bounce) {
    parallelFor(m, settings.threads, 16, [&](int i) {
      const Primitive& p = scene_.primitives[coarse_.primitive[i]];
      const Eigen::Matrix3d frame = tangentFrame(p, coarse_.normal[i]);
      const Eigen::Vector3d origin = coarse_.point[i] + kRayOffset * coarse_.normal[i];
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& local : directions) {
        const auto hit = scene_.bvh.closestHit({origin, frame * local}, 1e-6, 1e30);
        if (!hit) continue;
        if (scene_.primitives[hit->primitive].emits()) continue;  // counted as direct light
        const Eigen::Vector3f a = fine_.lookup(albedo_, *hit);
        // Bounce 1 reflects direct light (fine grid), later bounces the previous bounce.
        const Eigen::Vector3f s =
            bounce == 0 ? fine_.lookup(direct_, *hit) : coarse_.lookup(previous, *hit);
        sum += a.cwiseProduct(s).cast<double>();
      }
      // Cosine-weighted estimate of E / pi: the mean incoming radiance.
      next[i] = (sum / static_cast<double>(directions.size())).cast<float>();
    });
    for (int i = 0; i < m; ++i) indirect_[i] += next[i];
    previous = next;
  }
}

void LightMap::addSun(int threads) {
  const Sun& sun = *scene_.sun;
  const int n = static_cast<int>(fine_.point.size());
  if (n == 0) return;
  // The sun's strength is relative to the room's own light, so a patch stands out by the same
  // factor in a dim room as in a bright one: the median direct shading of the walls, floor and
  // ceiling (furniture texels, many of them hidden faces, would pull the median to zero).
  std::vector<float> luminance;
  for (int i = 0; i < n; ++i) {
    if (!isShell(scene_.primitives[fine_.primitive[i]])) continue;
    luminance.push_back(direct_[i].dot(Eigen::Vector3f(0.2126f, 0.7152f, 0.0722f)));
  }
  const auto middle = luminance.begin() + luminance.size() / 2;
  std::nth_element(luminance.begin(), middle, luminance.end());
  const float median = luminance.empty() ? 1e-3f : std::max(*middle, 1e-4f);
  sunShading_ = sun.colour * static_cast<float>(sun.strength * median);
  parallelFor(n, threads, 64, [&](int i) {
    const double cosine = -fine_.normal[i].dot(sun.direction);
    if (cosine <= 0.0) return;
    if (!sunReaches(scene_, fine_.point[i] + kRayOffset * fine_.normal[i])) return;
    direct_[i] += static_cast<float>(cosine) * sunShading_;
  });
}

LightMap::Layout LightMap::layOut(double roomTexel, double objectTexel) const {
  Layout layout;
  const auto& primitives = scene_.primitives;
  for (size_t i = 0; i < primitives.size(); ++i) {
    const Primitive& p = primitives[i];
    layout.firstPatch.push_back(static_cast<int>(layout.patches.size()));
    const double texel = isShell(p) ? roomTexel : objectTexel;
    for (int k = 0; k < p.patchCount(); ++k) {
      Patch patch;
      patch.offset = static_cast<int>(layout.point.size());
      patch.wraps = p.patchWrapsS(k);
      if (!p.emits()) {
        const Eigen::Vector2d size = p.patchSize(k);
        patch.nu = std::clamp(static_cast<int>(std::ceil(size.x() / texel - 0.25)), 1, 1024);
        patch.nv = std::clamp(static_cast<int>(std::ceil(size.y() / texel - 0.25)), 1, 1024);
      }
      for (int v = 0; v < patch.nv; ++v) {
        for (int u = 0; u < patch.nu; ++u) {
          Eigen::Vector3d q, n;
          p.patchPoint(k, (u + 0.5) / patch.nu, (v + 0.5) / patch.nv, q, n);
          layout.point.push_back(p.centre + p.rotation * q);
          layout.normal.push_back(p.rotation * n);
          layout.primitive.push_back(static_cast<int>(i));
          layout.patch.push_back(k);
          layout.st.emplace_back((u + 0.5) / patch.nu, (v + 0.5) / patch.nv);
        }
      }
      layout.patches.push_back(patch);
    }
  }
  return layout;
}

Eigen::Vector3f LightMap::directAt(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                                   int samplesPerAxis) const {
  Eigen::Vector3d irradiance = Eigen::Vector3d::Zero();
  const Eigen::Vector3d origin = point + kRayOffset * normal;
  const int samples = samplesPerAxis * samplesPerAxis;
  for (size_t l = 0; l < scene_.lights.size(); ++l) {
    const int index = scene_.lights[l].primitive;
    const Primitive& light = scene_.primitives[index];
    const bool sphere = light.shape == Shape::Sphere;
    const double area = sphere ? 4.0 * kPi * light.half.x() * light.half.x()
                               : 4.0 * light.half.x() * light.half.y();
    // Point-to-area sampling diverges as 1/r^2 next to the emitter; bounding r^2 below by
    // A / (pi N) caps each sample at pi / N, so E never exceeds pi * L, its physical maximum.
    const double nearest2 = area / (kPi * samples);
    double sum = 0.0;
    for (int j = 0; j < samplesPerAxis; ++j) {
      for (int i = 0; i < samplesPerAxis; ++i) {
        // One fixed jittered stratum per sample, identical for every receiving point.
        const auto a = static_cast<uint32_t>(i), b = static_cast<uint32_t>(j),
                   c = static_cast<uint32_t>(l);
        const double s = (i + hashUnit(a, b, c, 1)) / samplesPerAxis;
        const double t = (j + hashUnit(a, b, c, 2)) / samplesPerAxis;
        Eigen::Vector3d q, n;
        if (sphere) {
          // Uniform on the sphere: height uniform in [-1, 1], longitude uniform.
          const double y = 1.0 - 2.0 * t, ring = std::sqrt(std::max(0.0, 1.0 - y * y));
          n = {ring * std::cos(2 * kPi * s), y, ring * std::sin(2 * kPi * s)};
          q = light.centre + light.half.x() * n;
        } else {
          Eigen::Vector3d local, localNormal;
          light.patchPoint(0, s, t, local, localNormal);
          q = light.centre + light.rotation * local;
          n = light.rotation.col(2);
        }
        const Eigen::Vector3d toLight = q - origin;
        const double distance = toLight.norm();
        const double distance2 = std::max(distance * distance, nearest2);
        const Eigen::Vector3d direction = toLight / distance;
        const double cosReceiver = normal.dot(direction);
        const double cosLight = -n.dot(direction);
        if (cosReceiver <= 0.0 || cosLight <= 0.0) continue;
        if (scene_.bvh.occluded({origin, direction}, 1e-6, distance - 1e-4, index)) continue;
        sum += cosReceiver * cosLight / distance2;
      }
    }
    irradiance += light.emission.cast<double>() * (sum * area / samples);
  }
  return (irradiance / kPi).cast<float>();
}

Eigen::Vector3f LightMap::Layout::lookup(const std::vector<Eigen::Vector3f>& layer,
                                         const Hit& hit) const {
  const Patch& grid = patches[firstPatch[hit.primitive] + hit.patch];
  if (grid.nu == 0) return Eigen::Vector3f::Zero();
  const double x = hit.st.x() * grid.nu - 0.5, y = hit.st.y() * grid.nv - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const float wx = static_cast<float>(x - fx), wy = static_cast<float>(y - fy);
  int u0 = static_cast<int>(fx), u1 = u0 + 1;
  if (grid.wraps) {
    u0 = (u0 + grid.nu) % grid.nu;
    u1 = (u1 + grid.nu) % grid.nu;
  } else {
    u0 = std::clamp(u0, 0, grid.nu - 1);
    u1 = std::clamp(u1, 0, grid.nu - 1);
  }
  const int v0 = std::clamp(static_cast<int>(fy), 0, grid.nv - 1);
  const int v1 = std::clamp(static_cast<int>(fy) + 1, 0, grid.nv - 1);
  auto at = [&](int u, int v) { return layer[grid.offset + v * grid.nu + u]; };
  return (1 - wy) * ((1 - wx) * at(u0, v0) + wx * at(u1, v0)) +
         wy * ((1 - wx) * at(u0, v1) + wx * at(u1, v1));
}

Eigen::Vector3f LightMap::shading(const Hit& hit) const {
  return fine_.lookup(direct_, hit) + coarse_.lookup(indirect_, hit);
}

Eigen::Vector3f LightMap::directShading(const Hit& hit) const {
  return fine_.lookup(direct_, hit);
}

}  // namespace rig::synth
