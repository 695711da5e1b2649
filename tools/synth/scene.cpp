// Scene bookkeeping: room containment, adding primitives, solid lookup.
#include "tools/synth/scene.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace rig::synth {

bool Room::containsPlan(const Eigen::Vector2d& p, double margin) const {
  // Even-odd rule, then the distance to every wall segment.
  bool inside = false;
  const size_t n = outline.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = outline[i];
    const Eigen::Vector2d& b = outline[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  if (!inside) return false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d ab = outline[i] - outline[j];
    const double t = std::clamp((p - outline[j]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    if ((outline[j] + t * ab - p).norm() < margin) return false;
  }
  return true;
}

bool Room::contains(const Eigen::Vector3d& point, double margin) const {
  return point.y() > ceilingY + margin && point.y() < floorY - margin &&
         containsPlan({point.x(), point.z()}, margin);
}

int Scene::addMaterial(const Material& material) {
  materials.push_back(material);
  return static_cast<int>(materials.size()) - 1;
}

int Scene::addPrimitive(Primitive primitive) {
  primitive.object = static_cast<int>(objects.size()) - 1;
  primitives.push_back(primitive);
  return static_cast<int>(primitives.size()) - 1;
}

void Scene::finalize() {
  bvh = Bvh(primitives);
}

int Scene::solidContaining(const Eigen::Vector3d& point, double margin) const {
  for (size_t i = 0; i < primitives.size(); ++i) {
    if (primitives[i].contains(point, margin)) return static_cast<int>(i);
  }
  return -1;
}

Eigen::Matrix3d frameFromNormal(const Eigen::Vector3d& normal, const Eigen::Vector3d& xHint) {
  const Eigen::Vector3d z = normal.normalized();
  Eigen::Vector3d x = xHint - xHint.dot(z) * z;
  if (x.norm() < 1e-6) {
    x = std::fabs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    x -= x.dot(z) * z;
  }
  x.normalize();
  Eigen::Matrix3d frame;
  frame.col(0) = x;
  frame.col(1) = z.cross(x);
  frame.col(2) = z;
  return frame;
}

}  // namespace rig::synth
