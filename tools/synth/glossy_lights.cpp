// Emitters in a glossy lobe: outline clipped to the lobe's square, a few shadow rays.
#include "tools/synth/glossy_lights.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace rig::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSphereOutlineVertices = 16;
constexpr int kShadowRaysBesideCentre = 4;

using Polygon = std::vector<Eigen::Vector2d>;

double boundingRadius(const Primitive& p) {
  switch (p.shape) {
    case Shape::Sphere:
      return p.half.x();
    case Shape::Quad:
    case Shape::Cylinder:
      return std::hypot(p.half.x(), p.half.y());
    case Shape::Box:
      return p.half.norm();
  }
  return p.half.norm();
}

// The emitter's outline as seen from `origin`, in world offsets from it: a quad's corners, or
// the circle where the tangent cone touches a sphere (other shapes: their bounding sphere).
std::vector<Eigen::Vector3d> outline(const Primitive& p, const Eigen::Vector3d& origin) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d centre = p.centre - origin;
  if (p.shape == Shape::Quad) {
    for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      points.push_back(centre + p.rotation * Eigen::Vector3d(sx * p.half.x(), sy * p.half.y(), 0));
    }
    return points;
  }
  const double radius = boundingRadius(p), distance = centre.norm();
  if (distance <= radius) return points;
  const Eigen::Vector3d toward = centre / distance;
  const Eigen::Matrix3d frame = frameFromNormal(
      toward, std::fabs(toward.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  const double ratio = radius / distance;
  const Eigen::Vector3d circleCentre = toward * distance * (1.0 - ratio * ratio);
  const double circleRadius = radius * std::sqrt(1.0 - ratio * ratio);
  for (int k = 0; k < kSphereOutlineVertices; ++k) {
    const double angle = 2.0 * kPi * k / kSphereOutlineVertices;
    points.push_back(circleCentre + circleRadius * (std::cos(angle) * frame.col(0) +
                                                    std::sin(angle) * frame.col(1)));
  }
  return points;
}

// Sutherland-Hodgman against the half space keep(p) >= 0, keep linear along edges.
template <typename Point, typename Keep>
std::vector<Point> clip(const std::vector<Point>& polygon, Keep keep) {
  std::vector<Point> out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Point& a = polygon[i];
    const Point& b = polygon[(i + 1) % polygon.size()];
    const double ka = keep(a), kb = keep(b);
    if (ka >= 0.0) out.push_back(a);
    if ((ka >= 0.0) != (kb >= 0.0)) out.push_back(a + (b - a) * (ka / (ka - kb)));
  }
  return out;
}

// The outline projected onto the lobe's tangent plane and clipped to its square.
Polygon projectedInLobe(const Primitive& emitter, const GlossLobe& lobe) {
  const Eigen::Vector3d mirror = lobe.frame.col(2);
  // Only the part in front of the tangent plane projects; the square is within 90 degrees.
  const auto front = clip(outline(emitter, lobe.origin),
                          [&](const Eigen::Vector3d& p) { return p.dot(mirror) - 1e-6; });
  Polygon polygon;
  for (const Eigen::Vector3d& p : front) {
    polygon.emplace_back(p.dot(lobe.frame.col(0)) / p.dot(mirror),
                         p.dot(lobe.frame.col(1)) / p.dot(mirror));
  }
  const double w = lobe.halfWidth;
  for (int axis = 0; axis < 2; ++axis) {
    polygon = clip(polygon, [&](const Eigen::Vector2d& q) { return w - q[axis]; });
    polygon = clip(polygon, [&](const Eigen::Vector2d& q) { return w + q[axis]; });
  }
  return polygon;
}

double area(const Polygon& polygon) {
  double twice = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * std::fabs(twice);
}

// Share of shadow rays from the lobe's origin into the covered part that reach the emitter:
// one to the polygon's vertex mean, and some to points between it and spread-out vertices.
double visibleShare(const Scene& scene, const Light& light, const GlossLobe& lobe,
                    const Polygon& covered) {
  const Primitive& emitter = scene.primitives[light.primitive];
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& q : covered) mean += q;
  mean /= static_cast<double>(covered.size());
  std::vector<Eigen::Vector2d> targets{mean};
  const int beside = std::min<int>(kShadowRaysBesideCentre, static_cast<int>(covered.size()));
  for (int k = 0; k < beside; ++k) {
    targets.push_back(mean + 0.6 * (covered[k * covered.size() / beside] - mean));
  }
  int clear = 0;
  for (const Eigen::Vector2d& q : targets) {
    const Eigen::Vector3d direction =
        (lobe.frame.col(2) + q.x() * lobe.frame.col(0) + q.y() * lobe.frame.col(1)).normalized();
    if (direction.dot(lobe.normal) <= 0.0) continue;  // below the surface
    const Ray ray{lobe.origin, direction};
    const auto onEmitter = intersect(emitter, ray, 1e-6, 1e30);
    const double reach = onEmitter ? onEmitter->distance
                                   : std::max((emitter.centre - lobe.origin).dot(direction), 0.0);
    if (!scene.bvh.occluded(ray, 1e-6, reach, light.primitive)) ++clear;
  }
  return static_cast<double>(clear) / static_cast<double>(targets.size());
}

}  // namespace

// Share of the lobe's square a clipped outline covers.
double coverageOf(const Polygon& covered, const GlossLobe& lobe) {
  if (covered.size() < 3) return 0.0;
  return std::min(area(covered) / (4.0 * lobe.halfWidth * lobe.halfWidth), 1.0);
}

double lobeCoverage(const Primitive& emitter, const GlossLobe& lobe) {
  return coverageOf(projectedInLobe(emitter, lobe), lobe);
}

Eigen::Vector3f emittersInLobe(const Scene& scene, const GlossLobe& lobe) {
  Eigen::Vector3f gathered = Eigen::Vector3f::Zero();
  for (const Light& light : scene.lights) {
    const Primitive& emitter = scene.primitives[light.primitive];
    const Polygon covered = projectedInLobe(emitter, lobe);
    const double coverage = coverageOf(covered, lobe);
    if (coverage <= 0.0) continue;
    gathered +=
        static_cast<float>(coverage * visibleShare(scene, light, lobe, covered)) * emitter.emission;
  }
  return gathered;
}

}  // namespace rig::synth
