// Sunlight through the windows (see sunlight.h).
#include "tools/synth/sunlight.h"

#include <cmath>
#include <random>
#include <vector>

#include "tools/synth/material.h"

namespace rig::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool isWindow(const Scene& scene, int primitive) {
  for (const Light& light : scene.lights) {
    if (light.primitive == primitive) return light.type == "window";
  }
  return false;
}

// Stretches a wall window's glass (a quad whose local y is vertical) to the room's height,
// keeping its width and wall position; the scene's BVH is rebuilt.
void stretchToRoomHeight(Scene& scene, int glassPrimitive) {
  constexpr double kAboveFloor = 0.03, kBelowCeiling = 0.12;
  Primitive& glass = scene.primitives[glassPrimitive];
  const double top = scene.room.ceilingY + kBelowCeiling;  // y is down
  const double bottom = scene.room.floorY - kAboveFloor;
  glass.centre.y() = 0.5 * (top + bottom);
  glass.half.y() = 0.5 * (bottom - top);
  scene.finalize();
}

}  // namespace

bool addSunThroughWindow(Scene& scene, uint32_t seed, bool tallWindow) {
  std::vector<int> windows;
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    if (scene.lights[i].type == "window") windows.push_back(static_cast<int>(i));
  }
  if (windows.empty()) return false;
  std::mt19937 rng(seed * 2654435761u + 0x5u);
  Sun sun;
  sun.window = windows[std::uniform_int_distribution<int>(0, windows.size() - 1)(rng)];
  if (tallWindow) stretchToRoomHeight(scene, scene.lights[sun.window].primitive);
  const Primitive& glass = scene.primitives[scene.lights[sun.window].primitive];
  // The glass faces into the room (+z of its frame); y is down in the camera frame.
  Eigen::Vector3d inward = glass.rotation.col(2);
  inward.y() = 0.0;
  inward.normalize();
  const double azimuth = uniform(rng, -60.0, 60.0) * kPi / 180.0;
  // Through a tall window a lower sun (3-25 degrees) carries the patch across the floor and up
  // the opposite wall, as in the bedroom; the draw is the same, so the azimuth is too.
  const double elevation =
      (tallWindow ? uniform(rng, 3.0, 25.0) : uniform(rng, 5.0, 40.0)) * kPi / 180.0;
  const Eigen::Vector3d down = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d side = down.cross(inward).normalized();
  const Eigen::Vector3d horizontal = std::cos(azimuth) * inward + std::sin(azimuth) * side;
  sun.direction = (std::cos(elevation) * horizontal + std::sin(elevation) * down).normalized();
  // Blue before green: the order x86-64 builds evaluated the constructor's arguments in, so
  // renders there stay as they were and aarch64 draws the same sun.
  const float blue = static_cast<float>(uniform(rng, 0.7, 0.85));
  const float green = static_cast<float>(uniform(rng, 0.85, 0.95));
  sun.colour = Eigen::Vector3f(1.f, green, blue);
  sun.strength = uniform(rng, 2.5, 8.0);
  scene.sun = sun;
  return true;
}

bool sunReaches(const Scene& scene, const Eigen::Vector3d& origin) {
  if (!scene.sun) return false;
  const auto hit = scene.bvh.closestHit({origin, -scene.sun->direction}, 1e-6, 1e30);
  return hit && isWindow(scene, hit->primitive);
}

}  // namespace rig::synth
