// The classroom layout of `rig synth --style classroom`.
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "tools/synth/room_builder.h"

namespace rig::synth {
namespace rooms {

// A classroom: a large box room, a board on one wall, tall windows along the next one, a
// wooden dado, rows of school desks with chairs facing the board, pendant globes. Why: rooms
// full of one mid-tone wood under strong window light (lrg360's classroom) are what the
// living-room styles lack, and nets tuned on dark rooms darken exactly that wood.
void RoomBuilder::buildClassroom() {
  buildShell(true);
  paintClassroomShell();
  const int boardWall = uniformInt(rng_, 0, 3);
  const double sill = uniform(rng_, 0.95, 1.1);
  addDado(uniform(rng_, 0.75, sill - 0.05));
  addBoard(boardWall);
  addClassroomWindows((boardWall + 1) % 4, sill);
  if (uniform(rng_) < 0.85) addDoor();
  addDeskRows(boardWall);
  addPendantLamps();
  if (uniform(rng_) < 0.4) addCeilingLights();
  const int pictures = uniformInt(rng_, 1, 4);
  for (int i = 0; i < pictures; ++i) addPicture();
  const int small = uniformInt(rng_, 0, 2);
  for (int i = 0; i < small; ++i) addSmallThing();
}

// --- classroom pieces --------------------------------------------------------------------
void RoomBuilder::paintClassroomShell() {
  // Cream or pale paint (lrg360's classroom: linear 0.3-0.4), dark or mid wooden boards.
  const Vector3d cream = uniform3(rng_, Vector3d(0.3, 0.28, 0.2), Vector3d(0.7, 0.65, 0.55));
  scene_.materials[0] = makeMaterial("classroom paint", Pattern::Paint, cream, cream, 1, rng_);
  const Vector3d brown = Vector3d(0.1, 0.065, 0.04) * uniform(rng_, 0.4, 2.5);
  // Drawn in the order x86-64 builds evaluated them as arguments (last first), so renders there
  // stay as they were and aarch64 draws the same room.
  const double boardScale = uniform(rng_, 0.08, 0.2);
  const double boardAccent = uniform(rng_, 0.5, 0.8);
  scene_.materials[1] = makeMaterial("classroom boards", Pattern::Planks, brown,
                                     brown * boardAccent, boardScale, rng_);
  const Vector3d pale = uniform3(rng_, Vector3d(0.45, 0.43, 0.38), Vector3d(0.75, 0.73, 0.68));
  scene_.materials[2] = makeMaterial("classroom ceiling", Pattern::Paint, pale, pale, 1, rng_);
  scene_.objects.front().materials = {scene_.materials[0].name, scene_.materials[1].name,
                                      scene_.materials[2].name};
}

// Warm mid-tone wood, as school desks and chairs are (lrg360's: linear about 0.25 / 0.17 / 0.08).
Material RoomBuilder::classroomWood() {
  // Drawn in the order x86-64 builds evaluated them as arguments (last first), so renders there
  // stay as they were and aarch64 draws the same room.
  const double blue = uniform(rng_, 0.35, 0.6);
  const double green = uniform(rng_, 0.65, 0.85);
  const Vector3d hue(1.0, green, blue);
  const Vector3d base = uniform(rng_, 0.15, 0.6) * hue;
  const double grainScale = uniform(rng_, 0.008, 0.025);
  const double grainAccent = uniform(rng_, 0.6, 0.85);
  return makeMaterial("desk wood", Pattern::Wood, base, base * grainAccent, grainScale, rng_);
}

// Wooden or painted panelling on every wall up to `height`, in front of the skirting.
void RoomBuilder::addDado(double height) {
  Placement origin;
  origin.origin = Vector3d(bounds_.first.x() + 0.5 * scene_.room.extent.x(), scene_.room.floorY,
                           bounds_.first.y() + 0.5 * scene_.room.extent.y());
  beginObject("dado", origin, Vector3d(scene_.room.extent.x(), height, scene_.room.extent.y()),
              Vector3d(0, -height / 2, 0));
  const int m = material(uniform(rng_) < 0.6 ? classroomWood() : randomPaintedMaterial(rng_));
  for (const Wall& wall : walls_) {
    const Placement at = wallPlacement(wall, wall.length / 2);
    addBox(at, {-wall.length / 2 + 0.01, -height, 0}, {wall.length / 2 - 0.01, 0, 0.018}, m);
  }
}

void RoomBuilder::addBoard(int wallIndex) {
  const Wall& wall = walls_[wallIndex];
  const double width = std::min(uniform(rng_, 2.4, 4.0), wall.length - 1.2);
  const double height = uniform(rng_, 1.0, 1.25), bottom = uniform(rng_, 0.85, 0.95);
  const double centre = wall.length / 2 + uniform(rng_, -0.3, 0.3);
  if (scene_.room.floorY - scene_.room.ceilingY < bottom + height + 0.3) return;
  walls_[wallIndex].used.push_back({centre - width / 2 - 0.05, centre + width / 2 + 0.05});
  const Placement at = wallPlacement(wall, centre);
  beginObject("board", at, Vector3d(width + 0.1, height + 0.1, 0.04),
              Vector3d(0, -bottom - height / 2, 0.02));
  const Vector3d slate = uniform(rng_) < 0.5
                             ? uniform3(rng_, Vector3d(0.02, 0.04, 0.03), Vector3d(0.05, 0.1, 0.07))
                             : Vector3d::Constant(uniform(rng_, 0.02, 0.08));
  const int boardM = material(plainMaterial("blackboard", slate));
  const int frameM = material(classroomWood());
  addBox(at, {-width / 2 - 0.05, -bottom - height - 0.05, 0.018},
         {width / 2 + 0.05, -bottom + 0.05, 0.035}, frameM);
  addBox(at, {-width / 2, -bottom - height, 0.035}, {width / 2, -bottom, 0.04}, boardM);
  addBox(at, {-width / 2, -bottom + 0.02, 0.035}, {width / 2, -bottom + 0.04, 0.09}, frameM);
}

// 2-4 tall windows spread along one wall, brighter than a living room's.
void RoomBuilder::addClassroomWindows(int wallIndex, double sill) {
  const Wall& wall = walls_[wallIndex];
  const Room& room = scene_.room;
  const int count = std::clamp(static_cast<int>(wall.length / 2.2), 2, 4);
  const double width = std::min(uniform(rng_, 1.0, 1.6), wall.length / count - 0.4);
  const double height = std::min(uniform(rng_, 1.4, 2.2), room.floorY - room.ceilingY - sill - 0.2);
  for (int k = 0; k < count; ++k) {
    const double centre = wall.length * (k + 0.5) / count;
    if (!wallFree(wall, centre - width / 2 - 0.08, centre + width / 2 + 0.08)) continue;
    walls_[wallIndex].used.push_back({centre - width / 2 - 0.08, centre + width / 2 + 0.08});
    addWindowAt(wallPlacement(wall, centre), width, height, sill, 5.0, 14.0);
  }
}

// Rows of desks with chairs behind them, facing the board; places that are not free (the
// rig's clearance, the door's swing) are left empty.
void RoomBuilder::addDeskRows(int boardWallIndex) {
  const Wall& board = walls_[boardWallIndex];
  const Vector2d inward = board.inward, along = (board.end - board.start) / board.length;
  const double yaw = std::atan2(-inward.x(), -inward.y());  // local z faces the board
  const double rowGap = uniform(rng_, 1.0, 1.3), columnGap = uniform(rng_, 1.0, 1.45);
  const double first = uniform(rng_, 1.8, 2.5);
  const double w = uniform(rng_, 0.6, 0.75), d = uniform(rng_, 0.42, 0.52);
  const double h = uniform(rng_, 0.72, 0.78);
  const Material wood = classroomWood();
  const Material metal = plainMaterial("desk frame", Vector3d::Constant(uniform(rng_, 0.25, 0.6)));
  const double across = board.length;
  const double depth = std::fabs((scene_.room.extent.x() * along.y())) +
                       std::fabs((scene_.room.extent.y() * along.x()));
  for (double row = first; row < depth - 0.9; row += rowGap) {
    for (double column = 0.7; column < across - 0.6; column += columnGap) {
      // Inward first: the order x86-64 builds evaluated the two in.
      const double inwardJitter = uniform(rng_, -0.08, 0.08);
      const double alongJitter = uniform(rng_, -0.08, 0.08);
      const Vector2d spot =
          board.start + along * (column + alongJitter) + inward * (row + inwardJitter);
      Placement at;
      at.frame = yawFrame(yaw + uniform(rng_, -0.12, 0.12));
      at.origin = Vector3d(spot.x(), scene_.room.floorY, spot.y());
      const Footprint f = footprint(at, -w / 2 - 0.02, w / 2 + 0.02, -0.62, d / 2 + 0.02);
      if (!footprintFree(f)) continue;
      occupied_.push_back(f);
      addSchoolDesk(at, w, d, h, wood, metal);
    }
  }
}

// A desk (top and book shelf on a metal frame) and its chair behind it (local z < 0).
void RoomBuilder::addSchoolDesk(const Placement& at, double w, double d, double h,
                                const Material& wood, const Material& metal) {
  beginObject("school desk", at, Vector3d(w, h, d + 0.62), Vector3d(0, -h / 2, (d / 2 - 0.62) / 2));
  const int woodM = material(wood), metalM = material(metal);
  addBox(at, {-w / 2, -h, -d / 2}, {w / 2, -h + 0.025, d / 2}, woodM);
  addBox(at, {-w / 2 + 0.04, -h + 0.14, -d / 2 + 0.05}, {w / 2 - 0.04, -h + 0.15, d / 2 - 0.03},
         metalM);
  for (double x : {-w / 2 + 0.04, w / 2 - 0.04}) {
    for (double z : {-d / 2 + 0.05, d / 2 - 0.05}) {
      addShape(Shape::Cylinder, at, {x, -(h - 0.025) / 2, z}, {0.012, (h - 0.025) / 2, 0}, metalM);
    }
  }
  const double seat = 0.44, s = 0.4, z0 = -0.58;  // chair seat height, size, back edge
  addBox(at, {-s / 2, -seat, z0}, {s / 2, -seat + 0.02, z0 + s}, woodM);
  addBox(at, {-s / 2, -seat - 0.4, z0}, {s / 2, -seat - 0.18, z0 + 0.02}, woodM);
  for (double x : {-s / 2 + 0.03, s / 2 - 0.03}) {
    for (double z : {z0 + 0.03, z0 + s - 0.03}) {
      addShape(Shape::Cylinder, at, {x, -seat / 2, z}, {0.01, seat / 2, 0}, metalM);
    }
    addShape(Shape::Cylinder, at, {x, -seat - 0.2, z0 + 0.01}, {0.01, 0.2, 0}, metalM);
  }
}

// 2-6 glowing globes on cords in a grid under the ceiling, clear of the rig.
void RoomBuilder::addPendantLamps() {
  const Room& room = scene_.room;
  const int nx = uniformInt(rng_, 1, 2), nz = uniformInt(rng_, 2, 3);
  const double drop = uniform(rng_, 0.5, 0.9), radius = uniform(rng_, 0.12, 0.2);
  const double radiance = uniform(rng_, 4.0, 10.0);
  const Vector3d warm = uniform3(rng_, Vector3d(0.95, 0.85, 0.7), Vector3d(1.0, 0.95, 0.85));
  const Material cordM = plainMaterial("cord", Vector3d::Constant(0.05));
  for (int i = 0; i < nx; ++i) {
    for (int k = 0; k < nz; ++k) {
      const Vector2d c(bounds_.first.x() + room.extent.x() * (i + 0.5) / nx,
                       bounds_.first.y() + room.extent.y() * (k + 0.5) / nz);
      if (c.norm() < kCameraClearance + radius || !room.containsPlan(c, 0.5)) continue;
      Placement at;
      at.origin = Vector3d(c.x(), room.ceilingY, c.y());
      beginObject("pendant lamp", at, Vector3d(2 * radius, drop + radius, 2 * radius),
                  Vector3d(0, (drop + radius) / 2, 0));
      const int m = material(cordM);
      addShape(Shape::Cylinder, at, {0, drop / 2, 0}, {0.006, drop / 2, 0}, m);
      Primitive globe;
      globe.shape = Shape::Sphere;
      globe.centre = at.origin + Vector3d(0, drop + radius, 0);
      globe.half = Vector3d::Constant(radius);
      globe.material = m;
      globe.emission = (warm * radiance).cast<float>();
      scene_.lights.push_back({"pendant lamp", scene_.addPrimitive(globe)});
    }
  }
}

}  // namespace rooms

std::unique_ptr<Scene> generateClassroom(uint32_t seed, double /*baseline*/) {
  auto scene = std::make_unique<Scene>();
  rooms::RoomBuilder(*scene, seed, 0).buildClassroom();
  scene->finalize();
  return scene;
}

}  // namespace rig::synth
