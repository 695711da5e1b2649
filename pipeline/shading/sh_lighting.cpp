// SH projection with a per-size basis table, and shading from the coefficients.
#include "pipeline/shading/sh_lighting.h"

#include <algorithm>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"

namespace rig::shading {

namespace {

void basis(float x, float y, float z, float* out) {
  out[0] = 0.282094792f;
  out[1] = 0.488602512f * y;
  out[2] = 0.488602512f * z;
  out[3] = 0.488602512f * x;
  out[4] = 1.092548431f * x * y;
  out[5] = 1.092548431f * y * z;
  out[6] = 0.315391565f * (3.f * z * z - 1.f);
  out[7] = 1.092548431f * x * z;
  out[8] = 0.546274215f * (x * x - y * y);
}

// Cosine-lobe factors per band divided by pi, so the result is shading E / pi directly.
constexpr float kBandOverPi[9] = {1.f,   2.f / 3.f, 2.f / 3.f, 2.f / 3.f, 0.25f,
                                  0.25f, 0.25f,     0.25f,     0.25f};

}  // namespace

ShProjector::ShProjector(cv::Size mapSize) : size_(mapSize) {
  if (mapSize.width <= 0 || mapSize.width != 2 * mapSize.height) {
    throw Error("SH projection: map size " + std::to_string(mapSize.width) + "x" +
                std::to_string(mapSize.height) + " is not an equirect size");
  }
  const Equirect grid(mapSize.width, mapSize.height);
  weightedBasis_.resize(static_cast<size_t>(mapSize.area()) * 9);
  float* out = weightedBasis_.data();
  for (int v = 0; v < mapSize.height; ++v) {
    const float solidAngle = static_cast<float>(grid.texelSolidAngle(v));
    for (int u = 0; u < mapSize.width; ++u, out += 9) {
      const Eigen::Vector3d d = grid.direction(u, v);
      basis(static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z()), out);
      for (int k = 0; k < 9; ++k) out[k] *= solidAngle;
    }
  }
}

ShRadiance ShProjector::project(const cv::Mat& map) const {
  if (map.size() != size_ || map.type() != CV_32FC3 || !map.isContinuous()) {
    throw Error("SH projection: expected a continuous CV_32FC3 map of the projector's size");
  }
  ShRadiance sh;
  const float* texel = map.ptr<float>();
  const float* b = weightedBasis_.data();
  const size_t n = static_cast<size_t>(size_.area());
  for (size_t t = 0; t < n; ++t, texel += 3, b += 9) {
    for (int k = 0; k < 9; ++k) {
      sh.c[3 * k + 0] += b[k] * texel[0];
      sh.c[3 * k + 1] += b[k] * texel[1];
      sh.c[3 * k + 2] += b[k] * texel[2];
    }
  }
  return sh;
}

Eigen::Vector3f shShading(const ShRadiance& radiance, const Eigen::Vector3f& normal) {
  float y[9];
  basis(normal.x(), normal.y(), normal.z(), y);
  Eigen::Vector3f s = Eigen::Vector3f::Zero();
  for (int k = 0; k < 9; ++k) {
    const float f = kBandOverPi[k] * y[k];
    s += f * Eigen::Vector3f(radiance.c[3 * k], radiance.c[3 * k + 1], radiance.c[3 * k + 2]);
  }
  return s.cwiseMax(0.f);
}

}  // namespace rig::shading
