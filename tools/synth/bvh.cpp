// Bounding volume hierarchy: median splits on the longest axis, stack-based traversal.
#include "tools/synth/bvh.h"

#include <algorithm>
#include <numeric>

namespace rig::synth {

namespace {

// Slab test of the ray against an axis-aligned box; true if it overlaps (low, high).
bool hitsBox(const Eigen::Vector3d& origin, const Eigen::Vector3d& inverse,
             const Eigen::Vector3d& low, const Eigen::Vector3d& high, double tLow, double tHigh) {
  for (int a = 0; a < 3; ++a) {
    double t0 = (low[a] - origin[a]) * inverse[a];
    double t1 = (high[a] - origin[a]) * inverse[a];
    if (t0 > t1) std::swap(t0, t1);
    // NaN (0 * inf, a ray in the slab's plane) keeps the interval as it is.
    if (t0 > tLow) tLow = t0;
    if (t1 < tHigh) tHigh = t1;
    if (tLow > tHigh) return false;
  }
  return true;
}

}  // namespace

Bvh::Bvh(const std::vector<Primitive>& primitives) : primitives_(&primitives) {
  const int n = static_cast<int>(primitives.size());
  std::vector<Eigen::Vector3d> lows(n), highs(n);
  for (int i = 0; i < n; ++i) {
    primitives[i].bounds(lows[i], highs[i]);
    // Padding keeps flat primitives (quads) from giving zero-thickness boxes.
    lows[i].array() -= 1e-6;
    highs[i].array() += 1e-6;
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * n + 1);
  if (n > 0) build(0, n, lows, highs);
}

int Bvh::build(int begin, int end, const std::vector<Eigen::Vector3d>& lows,
               const std::vector<Eigen::Vector3d>& highs) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e300), high = Eigen::Vector3d::Constant(-1e300);
  for (int i = begin; i < end; ++i) {
    low = low.cwiseMin(lows[order_[i]]);
    high = high.cwiseMax(highs[order_[i]]);
  }
  nodes_[index].low = low;
  nodes_[index].high = high;
  if (end - begin <= 2) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  int axis = 0;
  (high - low).maxCoeff(&axis);
  const int middle = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](int a, int b) {
                     const double ca = lows[a][axis] + highs[a][axis];
                     const double cb = lows[b][axis] + highs[b][axis];
                     return ca < cb || (ca == cb && a < b);
                   });
  build(begin, middle, lows, highs);
  const int second = build(middle, end, lows, highs);
  nodes_[index].first = second;
  nodes_[index].count = 0;
  return index;
}

template <typename Visit>
void Bvh::traverse(const Ray& ray, double minDistance, double& maxDistance, Visit visit) const {
  if (nodes_.empty()) return;
  const Eigen::Vector3d inverse = ray.direction.cwiseInverse();
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!hitsBox(ray.origin, inverse, node.low, node.high, minDistance, maxDistance)) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        if (visit(order_[i])) return;
      }
    } else {
      const int self = static_cast<int>(&node - nodes_.data());
      stack[top++] = node.first;
      stack[top++] = self + 1;
    }
  }
}

std::optional<Hit> Bvh::closestHit(const Ray& ray, double minDistance, double maxDistance) const {
  std::optional<Hit> best;
  double limit = maxDistance;
  traverse(ray, minDistance, limit, [&](int i) {
    if (auto hit = intersect((*primitives_)[i], ray, minDistance, limit)) {
      limit = hit->distance;
      hit->primitive = i;
      best = hit;
    }
    return false;
  });
  return best;
}

bool Bvh::occluded(const Ray& ray, double minDistance, double maxDistance, int ignore) const {
  bool blocked = false;
  double limit = maxDistance;
  traverse(ray, minDistance, limit, [&](int i) {
    if (i == ignore) return false;
    blocked = intersect((*primitives_)[i], ray, minDistance, limit).has_value();
    return blocked;
  });
  return blocked;
}

}  // namespace rig::synth
