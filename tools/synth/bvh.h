// Bounding volume hierarchy over the primitives of a scene: nearest-hit and shadow queries.
#pragma once

#include <optional>
#include <vector>

#include "tools/synth/primitive.h"

namespace rig::synth {

class Bvh {
 public:
  Bvh() = default;
  // Keeps a pointer to `primitives`, which must outlive the hierarchy and not change.
  explicit Bvh(const std::vector<Primitive>& primitives);

  // Nearest hit with distance in (minDistance, maxDistance).
  std::optional<Hit> closestHit(const Ray& ray, double minDistance, double maxDistance) const;
  // Whether anything other than primitive `ignore` lies on the ray within the range.
  bool occluded(const Ray& ray, double minDistance, double maxDistance, int ignore) const;

 private:
  struct Node {
    Eigen::Vector3d low = Eigen::Vector3d::Zero(), high = Eigen::Vector3d::Zero();
    int first = 0;  // leaf: first index into order_; inner: index of the second child
    int count = 0;  // leaf: number of primitives; inner: 0 (first child follows the node)
  };
  int build(int begin, int end, const std::vector<Eigen::Vector3d>& lows,
            const std::vector<Eigen::Vector3d>& highs);
  template <typename Visit>
  void traverse(const Ray& ray, double minDistance, double& maxDistance, Visit visit) const;

  const std::vector<Primitive>* primitives_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<int> order_;
};

}  // namespace rig::synth
