// Seeded lattice value noise for the procedural textures.
#include "tools/synth/noise.h"

#include <algorithm>
#include <cmath>

namespace rig::synth {

namespace {

uint32_t mix(uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return h;
}

double fade(double t) {
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

double lattice(int32_t x, int32_t y, int32_t z, uint32_t seed) {
  return hashUnit(static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(z),
                  seed);
}

}  // namespace

uint32_t hashInts(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  uint32_t h = mix(a + 0x9e3779b9U);
  h = mix(h ^ (b + 0x85ebca6bU));
  h = mix(h ^ (c + 0xc2b2ae35U));
  return mix(h ^ (d + 0x27d4eb2fU));
}

double hashUnit(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  return (hashInts(a, b, c, d) >> 8) * (1.0 / 16777216.0);
}

double valueNoise(const Eigen::Vector3d& p, uint32_t seed) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto x = static_cast<int32_t>(fx), y = static_cast<int32_t>(fy),
             z = static_cast<int32_t>(fz);
  const double tx = fade(p.x() - fx), ty = fade(p.y() - fy), tz = fade(p.z() - fz);
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const double x00 = lerp(lattice(x, y, z, seed), lattice(x + 1, y, z, seed), tx);
  const double x10 = lerp(lattice(x, y + 1, z, seed), lattice(x + 1, y + 1, z, seed), tx);
  const double x01 = lerp(lattice(x, y, z + 1, seed), lattice(x + 1, y, z + 1, seed), tx);
  const double x11 = lerp(lattice(x, y + 1, z + 1, seed), lattice(x + 1, y + 1, z + 1, seed), tx);
  return lerp(lerp(x00, x10, ty), lerp(x01, x11, ty), tz);
}

double detailWeight(double period, double footprint) {
  return std::clamp(2.0 - 2.0 * footprint / (0.5 * period), 0.0, 1.0);
}

double fractalNoise(const Eigen::Vector3d& p, uint32_t seed, int octaves, double footprint) {
  double sum = 0.0, amplitude = 1.0, total = 0.0, frequency = 1.0;
  for (int i = 0; i < octaves; ++i) {
    const double keep = detailWeight(1.0 / frequency, footprint);
    const double value =
        keep > 0.0 ? valueNoise(p * frequency, seed + 101U * static_cast<uint32_t>(i)) : 0.5;
    sum += amplitude * (0.5 + keep * (value - 0.5));
    total += amplitude;
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum / total;
}

}  // namespace rig::synth
