// Analytic scene primitives of `rig synth` (quad, box, cylinder, sphere): ray hits and the
// surface parameterisation that the light maps are stored in.
#pragma once

#include <optional>

#include <Eigen/Core>

namespace rig::synth {

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  // unit
};

// Every primitive lives in its own local frame: world = centre + rotation * local.
// - Quad: the rectangle |x| <= half.x, |y| <= half.y of the plane z = 0; its front faces +z.
// - Box: |x|, |y|, |z| <= half.
// - Cylinder: axis along local y, radius half.x, |y| <= half.y, with both caps.
// - Sphere: radius half.x.
// Each primitive is covered by "patches" (one per face; a cylinder has side, -y cap, +y cap),
// each patch a unit square (s, t) in [0, 1]^2 onto which its light map texels are laid.
enum class Shape { Quad, Box, Cylinder, Sphere };

struct Primitive {
  Shape shape = Shape::Box;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5);
  int material = 0;
  int object = -1;                                     // index into Scene::objects
  Eigen::Vector3f emission = Eigen::Vector3f::Zero();  // radiance of an emitter, else zero

  bool emits() const { return emission.maxCoeff() > 0.f; }
  int patchCount() const;
  // World-space axis-aligned bounds.
  void bounds(Eigen::Vector3d& low, Eigen::Vector3d& high) const;
  // Size in metres of a patch along s and t (for texel counts and 2D textures).
  Eigen::Vector2d patchSize(int patch) const;
  // Whether the patch wraps around in s (cylinder side, sphere), for light map filtering.
  bool patchWrapsS(int patch) const;
  // Local-frame point and unit outward normal at patch coordinates (s, t).
  void patchPoint(int patch, double s, double t, Eigen::Vector3d& localPoint,
                  Eigen::Vector3d& localNormal) const;
  // True when the world point lies inside the solid (boxes, cylinders, spheres) grown by margin.
  bool contains(const Eigen::Vector3d& point, double margin) const;
};

struct Hit {
  double distance = 0.0;
  int primitive = -1;
  int patch = 0;
  Eigen::Vector2d st = Eigen::Vector2d::Zero();      // patch coordinates
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // world
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // world, outward (not flipped to the ray)
  Eigen::Vector3d localPoint = Eigen::Vector3d::Zero();
};

// Nearest hit with distance in (minDistance, maxDistance), or nothing. Fills everything but
// Hit::primitive.
std::optional<Hit> intersect(const Primitive& primitive, const Ray& ray, double minDistance,
                             double maxDistance);

}  // namespace rig::synth
