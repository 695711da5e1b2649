// The synthetic room: materials, primitives, lights and furniture of one `rig synth` scene.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tools/synth/bvh.h"
#include "tools/synth/material.h"
#include "tools/synth/primitive.h"

namespace rig::synth {

// Floor plan and heights, in the top camera frame (y down: the floor is at y = floorY > 0,
// the ceiling at y = ceilingY < 0). The outline is the floor polygon in (x, z).
struct Room {
  std::string shape;  // "box" or "L"
  std::vector<Eigen::Vector2d> outline;
  double floorY = 1.3;
  double ceilingY = -1.4;
  Eigen::Vector2d extent = Eigen::Vector2d::Zero();  // bounding width (x) and depth (z)

  // Whether (x, z) is inside the outline at least `margin` from every wall.
  bool containsPlan(const Eigen::Vector2d& xz, double margin) const;
  bool contains(const Eigen::Vector3d& point, double margin) const;
};

// A piece of furniture (or door, window frame, picture): what scene.json lists.
struct SceneObject {
  std::string type;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of its bounding box
  Eigen::Vector3d size = Eigen::Vector3d::Zero();      // bounding box size (x, y, z)
  double yawDegrees = 0.0;                             // rotation about the vertical axis
  std::vector<std::string> materials;
};

// An emitter primitive sampled for direct light.
struct Light {
  std::string type;  // "ceiling panel", "window", "lamp"
  int primitive = -1;
};

// Sunlight through the windows (rig synth --sun, sunlight.h): a distant light whose parallel
// rays enter only through window glass, so it lights sharp patches the near-field model of
// rig process cannot explain from the panorama (the sun itself is never in view).
struct Sun {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  // unit, the way the light travels
  Eigen::Vector3f colour = Eigen::Vector3f::Ones();      // max channel 1
  // Shading at normal incidence as a multiple of the median direct shading of the room's
  // texels (the light map resolves it to absolute units: LightMap::sunShading).
  double strength = 4.0;
  int window = -1;  // index into Scene::lights of the window it was aimed through
};

struct Scene {
  Room room;
  std::optional<Sun> sun;
  std::vector<Material> materials;
  std::vector<Primitive> primitives;
  std::vector<SceneObject> objects;
  std::vector<Light> lights;
  Bvh bvh;  // over `primitives`; built by finalize()

  Scene() = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  int addMaterial(const Material& material);
  // Adds a primitive to the current object (the last one added) and returns its index.
  int addPrimitive(Primitive primitive);
  void finalize();
  // Index of a solid primitive containing the point (grown by margin), or -1.
  int solidContaining(const Eigen::Vector3d& point, double margin) const;
};

// Builds the room for `seed`. The cameras are at the origin and (0, baseline, 0); nothing is
// placed within 0.6 m (horizontally) of them. `wardrobes` > 0 tall cabinets (up to the ceiling)
// are placed before the other furniture (so the rest of the layout differs); with 0 the room is
// the one every earlier version built for the seed.
std::unique_ptr<Scene> generateRoom(uint32_t seed, double baseline, int wardrobes = 0);
// A classroom for `seed`: rows of school desks and chairs facing a board, 2-4 tall windows
// along the next wall, a wooden dado, pendant globes (the same camera clearance).
std::unique_ptr<Scene> generateClassroom(uint32_t seed, double baseline);

// World frame with columns (x, y, z) whose z is `normal`, x is `xHint` made orthogonal.
Eigen::Matrix3d frameFromNormal(const Eigen::Vector3d& normal, const Eigen::Vector3d& xHint);

}  // namespace rig::synth
