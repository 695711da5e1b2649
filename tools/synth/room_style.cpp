// Dark modern interior restyling of a generated room (see room_style.h).
#include "tools/synth/room_style.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "pipeline/core/error.h"

namespace rig::synth {

namespace {

using Eigen::Vector3d;

// Linear albedo ranges, read off interiors like lrg360's bedroom: black lacquer, leather and
// steel frames reflect 0.1-2 % (its ground truth is sRGB 3/255 there, about 0.1 % linear),
// dark-stained oak 4-15 %, concrete 20-45 %, white ceilings 70-85 %.
Vector3d grey(double value, std::mt19937& rng, double tint) {
  // Drawn in the order x86-64 builds evaluated the constructor's arguments (last first), so
  // renders there stay as they were and aarch64 draws the same room.
  const double blue = uniform(rng, -tint, tint);
  const double green = uniform(rng, -tint, tint);
  const double red = uniform(rng, -tint, tint);
  const Vector3d shift(red, green, blue);
  return (value * (Vector3d::Ones() + shift)).cwiseMax(0.0).cwiseMin(0.9);
}

Material darkWall(const Material& original, std::mt19937& rng) {
  const double choice = uniform(rng);
  if (choice < 0.5) {
    const Vector3d base = grey(uniform(rng, 0.18, 0.45), rng, 0.04);
    const double scale = uniform(rng, 0.4, 1.5);  // before the accent, as on x86-64
    const double accent = uniform(rng, 0.55, 0.8);
    return makeMaterial("concrete", Pattern::Marble, base, base * accent, scale, rng);
  }
  if (choice < 0.72) {
    return makeMaterial("grey paint", Pattern::Paint, grey(uniform(rng, 0.12, 0.6), rng, 0.05),
                        Vector3d::Zero(), 1, rng);
  }
  if (choice < 0.82) {  // a black or charcoal room
    return makeMaterial("charcoal paint", Pattern::Paint, grey(uniform(rng, 0.01, 0.06), rng, 0.05),
                        Vector3d::Zero(), 1, rng);
  }
  Material kept = original;  // the classic wall, greyed
  kept.base = kept.base * 0.5 + Vector3d::Constant(kept.base.mean() * 0.5);
  kept.accent = kept.accent * 0.5 + Vector3d::Constant(kept.accent.mean() * 0.5);
  return kept;
}

Material darkFloor(const Material& original, std::mt19937& rng) {
  const double choice = uniform(rng);
  if (choice < 0.65) return darkPlanksMaterial("dark planks", 0.4, 2.2, rng);
  if (choice < 0.85) {
    const Vector3d base = grey(uniform(rng, 0.03, 0.2), rng, 0.05);
    const double scale = uniform(rng, 0.3, 0.8);  // before the accent, as on x86-64
    const double accent = uniform(rng, 0.5, 1.5);
    return makeMaterial("dark tiles", Pattern::Tiles, base, base * accent, scale, rng);
  }
  return original;
}

// Furniture and fittings: many black or dark grey, the rest kept but often darker.
Material darkFurniture(const Material& original, std::mt19937& rng, double blackShare) {
  if (original.name.rfind("decor", 0) == 0 && uniform(rng) < 0.6) return original;
  const double choice = uniform(rng);
  if (choice < blackShare) {
    const double black = std::exp(uniform(rng, std::log(0.001), std::log(0.03)));
    return makeMaterial("black", Pattern::Paint, grey(black, rng, 0.15), Vector3d::Zero(), 1, rng);
  }
  if (choice < blackShare + 0.2) {
    return makeMaterial("dark grey", Pattern::Paint, grey(uniform(rng, 0.04, 0.15), rng, 0.08),
                        Vector3d::Zero(), 1, rng);
  }
  Material kept = original;
  const double darker = uniform(rng, 0.3, 1.0);
  kept.base *= darker;
  kept.accent *= darker;
  return kept;
}

}  // namespace

const char* roomStyleName(RoomStyle style) {
  switch (style) {
    case RoomStyle::Dark:
      return "dark";
    case RoomStyle::Noir:
      return "noir";
    case RoomStyle::Classroom:
      return "classroom";
    default:
      return "classic";
  }
}

RoomStyle parseRoomStyle(const std::string& text) {
  if (text == "classic") return RoomStyle::Classic;
  if (text == "dark") return RoomStyle::Dark;
  if (text == "noir") return RoomStyle::Noir;
  if (text == "classroom") return RoomStyle::Classroom;
  throw Error("room style '" + text + "' is not classic, dark, noir or classroom");
}

void applyDarkInteriorStyle(Scene& scene, uint32_t seed, double blackShare) {
  if (scene.materials.size() < 3) throw Error("dark style: the room has no shell materials");
  std::mt19937 rng(seed ^ 0xda4c0b1eU);
  scene.materials[0] = darkWall(scene.materials[0], rng);
  scene.materials[1] = darkFloor(scene.materials[1], rng);
  for (size_t i = 3; i < scene.materials.size(); ++i) {        // 2, the ceiling, stays light
    if (scene.materials[i].name == "light housing") continue;  // the ceiling lights' casing
    Material repainted = darkFurniture(scene.materials[i], rng, blackShare);
    // The style darkens: a piece already darker than its new paint (black metal) stays.
    if (repainted.base.mean() < scene.materials[i].base.mean()) scene.materials[i] = repainted;
  }
  // Uneven light: each emitter between a quarter and twice its classic radiance, so one lamp
  // or window often dominates and shadows are deeper than in the evenly lit classic rooms.
  for (const Light& light : scene.lights) {
    scene.primitives[light.primitive].emission *=
        static_cast<float>(std::exp(uniform(rng, std::log(0.25), std::log(2.0))));
  }
  // The material names scene.json lists per object follow the repaint.
  for (SceneObject& object : scene.objects) object.materials.clear();
  for (const Primitive& primitive : scene.primitives) {
    if (primitive.object < 0 || primitive.emits()) continue;
    auto& names = scene.objects[primitive.object].materials;
    const std::string& name = scene.materials[primitive.material].name;
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
}

}  // namespace rig::synth
