// Normals as the cross product of the two image-axis tangents of the point map.
#include "pipeline/shading/depth_normals.h"

#include <cmath>

#include <Eigen/Geometry>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/point_cloud.h"

namespace rig::shading {

namespace {

bool validDepth(float d) {
  return d > 0.f && std::isfinite(d);
}

// Tangent along one axis from the two neighbours (either may be missing): the side whose depth
// is nearer the centre's, since the other side may be across an occlusion edge.
bool tangent(const Eigen::Vector3f& centre, float centreDepth, const Eigen::Vector3f* before,
             float beforeDepth, const Eigen::Vector3f* after, float afterDepth,
             Eigen::Vector3f& out) {
  const bool hasBefore = before != nullptr && validDepth(beforeDepth);
  const bool hasAfter = after != nullptr && validDepth(afterDepth);
  if (!hasBefore && !hasAfter) return false;
  const bool useAfter = hasAfter && (!hasBefore || std::fabs(afterDepth - centreDepth) <=
                                                       std::fabs(beforeDepth - centreDepth));
  out = useAfter ? Eigen::Vector3f(*after - centre) : Eigen::Vector3f(centre - *before);
  return true;
}

}  // namespace

cv::Mat normalsFromDepth(const cv::Mat& depth) {
  requireEquirect(depth, "depth map");
  if (depth.type() != CV_32FC1) throw Error("depth map: expected one float channel");
  const cv::Mat points = pointMapFromDepth(depth);
  const int w = depth.cols;
  const int h = depth.rows;
  cv::Mat normals(depth.size(), CV_32FC3, cv::Scalar::all(0));
  for (int v = 0; v < h; ++v) {
    const float* d = depth.ptr<float>(v);
    const float* dUp = v > 0 ? depth.ptr<float>(v - 1) : nullptr;
    const float* dDown = v + 1 < h ? depth.ptr<float>(v + 1) : nullptr;
    const auto* p = points.ptr<Eigen::Vector3f>(v);
    const auto* pUp = v > 0 ? points.ptr<Eigen::Vector3f>(v - 1) : nullptr;
    const auto* pDown = v + 1 < h ? points.ptr<Eigen::Vector3f>(v + 1) : nullptr;
    auto* out = normals.ptr<Eigen::Vector3f>(v);
    for (int u = 0; u < w; ++u) {
      if (!validDepth(d[u])) continue;
      const int left = u == 0 ? w - 1 : u - 1;
      const int right = u + 1 == w ? 0 : u + 1;
      Eigen::Vector3f alongU, alongV;
      if (!tangent(p[u], d[u], &p[left], d[left], &p[right], d[right], alongU)) continue;
      if (!tangent(p[u], d[u], pUp ? &pUp[u] : nullptr, dUp ? dUp[u] : 0.f,
                   pDown ? &pDown[u] : nullptr, dDown ? dDown[u] : 0.f, alongV)) {
        continue;
      }
      Eigen::Vector3f n = alongU.cross(alongV);
      const float length = n.norm();
      if (!(length > 0.f) || !std::isfinite(length)) continue;
      n /= length;
      if (n.dot(p[u]) > 0.f) n = -n;
      out[u] = n;
    }
  }
  return normals;
}

}  // namespace rig::shading
