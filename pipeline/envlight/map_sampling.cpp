// Bilinear equirect look-up with seam wrap.
#include "pipeline/envlight/map_sampling.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/equirect.h"

namespace rig::envlight {

Eigen::Vector3f sampleMap(const cv::Mat& map, const Eigen::Vector3d& direction) {
  const Equirect grid = Equirect::of(map);
  const Eigen::Vector2d p = grid.pixel(direction);
  const double u0 = std::floor(p.x());
  const double v0 = std::floor(p.y());
  const float fu = static_cast<float>(p.x() - u0);
  const float fv = static_cast<float>(p.y() - v0);
  const auto column = [&](double u) {
    int c = static_cast<int>(u) % map.cols;
    return c < 0 ? c + map.cols : c;
  };
  const auto row = [&](double v) { return std::clamp(static_cast<int>(v), 0, map.rows - 1); };
  const int ca = column(u0), cb = column(u0 + 1);
  const int ra = row(v0), rb = row(v0 + 1);
  const auto texel = [&](int r, int c) {
    const cv::Vec3f t = map.at<cv::Vec3f>(r, c);
    return Eigen::Vector3f(t[0], t[1], t[2]);
  };
  return (1.f - fv) * ((1.f - fu) * texel(ra, ca) + fu * texel(ra, cb)) +
         fv * ((1.f - fu) * texel(rb, ca) + fu * texel(rb, cb));
}

}  // namespace rig::envlight
