// Brute-force cosine-weighted sum over an illumination map.
#include "pipeline/shading/exact_shading.h"

#include <memory>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/shading/shading_map.h"

namespace rig::shading {

namespace {
constexpr float kInvPi = 0.318309886f;
}

CosineSum::CosineSum(cv::Size mapSize) : size_(mapSize) {
  if (mapSize.width <= 0 || mapSize.width != 2 * mapSize.height) {
    throw Error("cosine sum: map size " + std::to_string(mapSize.width) + "x" +
                std::to_string(mapSize.height) + " is not an equirect size");
  }
  const Equirect grid(mapSize.width, mapSize.height);
  const size_t n = static_cast<size_t>(mapSize.area());
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  solidAngle_.resize(mapSize.height);
  size_t t = 0;
  for (int v = 0; v < mapSize.height; ++v) {
    solidAngle_[v] = static_cast<float>(grid.texelSolidAngle(v));
    for (int u = 0; u < mapSize.width; ++u, ++t) {
      const Eigen::Vector3d d = grid.direction(u, v);
      x_[t] = static_cast<float>(d.x());
      y_[t] = static_cast<float>(d.y());
      z_[t] = static_cast<float>(d.z());
    }
  }
}

Eigen::Vector3f CosineSum::shading(const cv::Mat& map, const Eigen::Vector3f& normal) const {
  if (map.size() != size_ || map.type() != CV_32FC3 || !map.isContinuous()) {
    throw Error("cosine sum: expected a continuous CV_32FC3 map of the table's size");
  }
  const float* texel = map.ptr<float>();
  double sum[3] = {0, 0, 0};
  size_t t = 0;
  for (int v = 0; v < size_.height; ++v) {
    float row[3] = {0, 0, 0};
    for (int u = 0; u < size_.width; ++u, ++t) {
      const float cosine = x_[t] * normal.x() + y_[t] * normal.y() + z_[t] * normal.z();
      const float weight = cosine > 0.f ? cosine : 0.f;
      row[0] += weight * texel[3 * t];
      row[1] += weight * texel[3 * t + 1];
      row[2] += weight * texel[3 * t + 2];
    }
    for (int c = 0; c < 3; ++c) sum[c] += static_cast<double>(row[c]) * solidAngle_[v];
  }
  return Eigen::Vector3f(static_cast<float>(sum[0]), static_cast<float>(sum[1]),
                         static_cast<float>(sum[2])) *
         kInvPi;
}

Eigen::Vector3f exactShading(const envlight::NearFieldLight& light, const Eigen::Vector3f& point,
                             const Eigen::Vector3f& normal, cv::Size mapSize) {
  // One table per thread and size: a reference run over many pixels builds it once.
  thread_local std::unique_ptr<CosineSum> table;
  if (!table || table->mapSize() != mapSize) table = std::make_unique<CosineSum>(mapSize);
  thread_local cv::Mat map;
  light.illuminationMap(probePoint(light, point, normal), mapSize, map);
  return table->shading(map, normal);
}

}  // namespace rig::shading
