// RoomBuilder's shared pieces: placement on walls and floor, the shell, doors, windows, lights,
// pictures and small things.
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "tools/synth/room_builder.h"

namespace rig::synth {
namespace rooms {

// --- helpers ---------------------------------------------------------------------------
void RoomBuilder::beginObject(const std::string& type, const Placement& at, const Vector3d& size,
                              const Vector3d& localCentre) {
  SceneObject object;
  object.type = type;
  object.position = at.origin + at.frame * localCentre;
  object.size = size;
  object.yawDegrees = std::atan2(at.frame(0, 2), at.frame(2, 2)) * 180.0 / kPi;
  scene_.objects.push_back(object);
}

int RoomBuilder::material(const Material& m) {
  scene_.objects.back().materials.push_back(m.name);
  return scene_.addMaterial(m);
}

int RoomBuilder::addShape(Shape shape, const Placement& at, const Vector3d& centre,
                          const Vector3d& half, int materialIndex, const Matrix3d& localRotation) {
  Primitive p;
  p.shape = shape;
  p.centre = at.origin + at.frame * centre;
  p.rotation = at.frame * localRotation;
  p.half = half;
  p.material = materialIndex;
  return scene_.addPrimitive(p);
}

// Box from local min/max corners.
int RoomBuilder::addBox(const Placement& at, const Vector3d& low, const Vector3d& high,
                        int materialIndex) {
  return addShape(Shape::Box, at, 0.5 * (low + high), 0.5 * (high - low), materialIndex);
}

Footprint RoomBuilder::footprint(const Placement& at, double xLow, double xHigh, double zLow,
                                 double zHigh) const {
  Footprint f{Vector2d::Constant(1e9), Vector2d::Constant(-1e9)};
  for (double x : {xLow, xHigh}) {
    for (double z : {zLow, zHigh}) {
      const Vector3d w = at.origin + at.frame * Vector3d(x, 0, z);
      f.low = f.low.cwiseMin(Vector2d(w.x(), w.z()));
      f.high = f.high.cwiseMax(Vector2d(w.x(), w.z()));
    }
  }
  return f;
}

bool RoomBuilder::footprintFree(const Footprint& f) const {
  for (const Vector2d& corner :
       {f.low, f.high, Vector2d(f.low.x(), f.high.y()), Vector2d(f.high.x(), f.low.y())}) {
    if (!scene_.room.containsPlan(corner, -0.015)) return false;
  }
  // The floor plan is rectilinear: checking the centre and the corners misses no notch
  // for pieces smaller than the notch, which holds for every piece here.
  if (!scene_.room.containsPlan(0.5 * (f.low + f.high), 0.0)) return false;
  const Vector2d nearest = Vector2d::Zero().cwiseMax(f.low).cwiseMin(f.high);
  if (nearest.norm() < kCameraClearance) return false;
  for (const Footprint& o : occupied_) {
    if (f.overlaps(o, 0.05)) return false;
  }
  return true;
}

Placement RoomBuilder::wallPlacement(const Wall& wall, double along) const {
  const Vector2d p = wall.start + (wall.end - wall.start) / wall.length * along;
  const Vector3d inward(wall.inward.x(), 0.0, wall.inward.y());
  Placement at;
  at.frame = frameFromNormal(inward, Vector3d::UnitY().cross(inward));
  // frameFromNormal makes y = z x x; with x = y_world x z this is +y (down).
  at.origin = Vector3d(p.x(), scene_.room.floorY, p.y()) + 0.005 * inward;
  return at;
}

bool RoomBuilder::wallFree(const Wall& wall, double a, double b) const {
  if (a < 0.05 || b > wall.length - 0.05) return false;
  for (const auto& u : wall.used) {
    if (a < u.second + 0.1 && u.first < b + 0.1) return false;
  }
  return true;
}

// Finds a wall slot of `width` whose footprint (depth into the room) is free.
bool RoomBuilder::findWallSlot(double width, double depth, Placement& at, int& wallIndex,
                               double& centre, bool needFloor) {
  for (int attempt = 0; attempt < 40; ++attempt) {
    const int w = uniformInt(rng_, 0, static_cast<int>(walls_.size()) - 1);
    const Wall& wall = walls_[w];
    if (wall.length < width + 0.2) continue;
    const double c = uniform(rng_, width / 2 + 0.06, wall.length - width / 2 - 0.06);
    if (!wallFree(wall, c - width / 2, c + width / 2)) continue;
    Placement candidate = wallPlacement(wall, c);
    if (needFloor && !footprintFree(footprint(candidate, -width / 2, width / 2, 0, depth))) {
      continue;
    }
    at = candidate;
    wallIndex = w;
    centre = c;
    return true;
  }
  return false;
}

void RoomBuilder::claim(int wall, double centre, double width, const Footprint& f) {
  walls_[wall].used.push_back({centre - width / 2, centre + width / 2});
  occupied_.push_back(f);
}

bool RoomBuilder::placeAgainstWall(double width, double depth, Placement& at) {
  int wall;
  double centre;
  if (!findWallSlot(width, depth, at, wall, centre)) return false;
  claim(wall, centre, width, footprint(at, -width / 2, width / 2, 0, depth));
  return true;
}

bool RoomBuilder::findFloorSpot(double halfX, double halfZ, Placement& at, bool anyYaw) {
  const Room& room = scene_.room;
  for (int attempt = 0; attempt < 60; ++attempt) {
    const Vector2d p = uniform2(rng_, bounds_.first, bounds_.second);
    const double yaw = anyYaw ? uniform(rng_, 0, 2 * kPi) : uniformInt(rng_, 0, 3) * kPi / 2;
    Placement candidate;
    candidate.frame = yawFrame(yaw);
    candidate.origin = Vector3d(p.x(), room.floorY, p.y());
    const Footprint f = footprint(candidate, -halfX, halfX, -halfZ, halfZ);
    if (!footprintFree(f)) continue;
    at = candidate;
    occupied_.push_back(f);
    return true;
  }
  return false;
}

// --- the shell ---------------------------------------------------------------------------
// A box or L room of 3-8 m, or (`classroom`) a box room of 6-10 by 6-9 m, up to 3.6 m high.
void RoomBuilder::buildShell(bool classroom) {
  Room& room = scene_.room;
  const double width = classroom ? uniform(rng_, 6.0, 10.0) : uniform(rng_, 3.0, 8.0);
  const double depth = classroom ? uniform(rng_, 6.0, 9.0) : uniform(rng_, 3.0, 8.0);
  const double height = classroom ? uniform(rng_, 2.8, 3.6) : uniform(rng_, 2.4, 3.2);
  const double cameraHeight = uniform(rng_, 1.0, 1.6);
  room.floorY = cameraHeight;
  room.ceilingY = cameraHeight - height;
  room.extent = {width, depth};
  std::vector<Vector2d> outline;
  std::vector<std::pair<Vector2d, Vector2d>> floorRects;
  const bool lShape = !classroom && width > 4.0 && depth > 4.0 && uniform(rng_) < 0.5;
  if (lShape) {
    room.shape = "L";
    const double nw = uniform(rng_, 0.35, 0.55) * width, nd = uniform(rng_, 0.35, 0.55) * depth;
    outline = {
        {0, 0},    {width, 0}, {width, depth - nd}, {width - nw, depth - nd}, {width - nw, depth},
        {0, depth}};
    floorRects = {{{0, 0}, {width, depth - nd}}, {{0, depth - nd}, {width - nw, depth}}};
  } else {
    room.shape = "box";
    outline = {{0, 0}, {width, 0}, {width, depth}, {0, depth}};
    floorRects = {{{0, 0}, {width, depth}}};
  }
  // Mirror at random so the notch of an L lands in any corner.
  const bool flipX = uniform(rng_) < 0.5, flipZ = uniform(rng_) < 0.5;
  auto mirror = [&](Vector2d p) {
    if (flipX) p.x() = width - p.x();
    if (flipZ) p.y() = depth - p.y();
    return p;
  };
  for (auto& p : outline) p = mirror(p);
  for (auto& r : floorRects) {
    const Vector2d a = mirror(r.first), b = mirror(r.second);
    r = {a.cwiseMin(b), a.cwiseMax(b)};
  }
  // Camera somewhere at least 1 m from every wall; the room is then shifted so it is at 0.
  room.outline = outline;
  Vector2d camera(width / 2, depth / 2);
  for (int attempt = 0; attempt < 200; ++attempt) {
    const Vector2d c = uniform2(rng_, Vector2d(1.0, 1.0), Vector2d(width - 1.0, depth - 1.0));
    if (room.containsPlan(c, 1.0)) {
      camera = c;
      break;
    }
  }
  for (auto& p : room.outline) p -= camera;
  for (auto& r : floorRects) r = {r.first - camera, r.second - camera};
  bounds_ = {-camera, Vector2d(width, depth) - camera};

  const Material wallMaterial = randomWallMaterial(rng_);
  const Material floorMaterial = randomFloorMaterial(rng_);
  const Material ceilingMaterial = randomCeilingMaterial(rng_);
  SceneObject shell;
  shell.type = room.shape == "L" ? "L-shaped room" : "box room";
  shell.position = Vector3d(bounds_.first.x() + width / 2, 0.5 * (room.floorY + room.ceilingY),
                            bounds_.first.y() + depth / 2);
  shell.size = Vector3d(width, height, depth);
  shell.materials = {wallMaterial.name, floorMaterial.name, ceilingMaterial.name};
  scene_.objects.push_back(shell);
  const int wallM = scene_.addMaterial(wallMaterial);
  const int floorM = scene_.addMaterial(floorMaterial);
  const int ceilingM = scene_.addMaterial(ceilingMaterial);
  // Skirting boards (a second wall material) in some rooms.
  const bool skirting = uniform(rng_) < 0.6;
  const int skirtingM =
      scene_.addMaterial(uniform(rng_) < 0.5 ? randomWoodMaterial(rng_)
                                             : plainMaterial("skirting", {0.75, 0.75, 0.72}));

  constexpr double kOverlap = 0.002;  // quads overlap at seams so no ray slips between them
  for (const auto& r : floorRects) {
    const Vector2d c = 0.5 * (r.first + r.second), h = 0.5 * (r.second - r.first);
    for (bool isFloor : {true, false}) {
      Primitive p;
      p.shape = Shape::Quad;
      p.centre = Vector3d(c.x(), isFloor ? room.floorY : room.ceilingY, c.y());
      p.rotation = frameFromNormal(Vector3d(0, isFloor ? -1 : 1, 0), Vector3d::UnitX());
      p.half = Vector3d(h.x() + kOverlap, h.y() + kOverlap, 0);
      p.material = isFloor ? floorM : ceilingM;
      scene_.addPrimitive(p);
    }
  }
  const size_t n = room.outline.size();
  for (size_t i = 0; i < n; ++i) {
    Wall wall;
    wall.start = room.outline[i];
    wall.end = room.outline[(i + 1) % n];
    wall.length = (wall.end - wall.start).norm();
    const Vector2d along = (wall.end - wall.start) / wall.length;
    wall.inward = Vector2d(-along.y(), along.x());
    const Vector2d middle = 0.5 * (wall.start + wall.end);
    if (!room.containsPlan(middle + 0.01 * wall.inward, 0.0)) wall.inward = -wall.inward;
    Primitive p;
    p.shape = Shape::Quad;
    p.centre = Vector3d(middle.x(), 0.5 * (room.floorY + room.ceilingY), middle.y());
    const Vector3d inward(wall.inward.x(), 0, wall.inward.y());
    p.rotation = frameFromNormal(inward, Vector3d(along.x(), 0, along.y()));
    p.half = Vector3d(wall.length / 2 + kOverlap, height / 2 + kOverlap, 0);
    p.material = wallM;
    scene_.addPrimitive(p);
    if (skirting) {
      Primitive board;
      board.shape = Shape::Box;
      board.centre = Vector3d(middle.x(), room.floorY - 0.05, middle.y()) + 0.006 * inward;
      board.rotation = p.rotation;
      board.half = Vector3d(wall.length / 2 - 0.012, 0.05, 0.006);
      board.material = skirtingM;
      scene_.addPrimitive(board);
    }
    walls_.push_back(wall);
  }
}

void RoomBuilder::addCeilingLights() {
  const Room& room = scene_.room;
  const int count = uniformInt(rng_, 1, 3);
  const Vector3d warm = uniform3(rng_, Vector3d(0.9, 0.85, 0.7), Vector3d(1.0, 0.95, 0.9));
  const double radiance = uniform(rng_, 6.0, 14.0);
  for (int i = 0; i < count; ++i) {
    const double hx = uniform(rng_, 0.15, 0.6), hz = uniform(rng_, 0.15, 0.35);
    for (int attempt = 0; attempt < 40; ++attempt) {
      const Vector2d c = uniform2(rng_, bounds_.first, bounds_.second);
      if (!room.containsPlan(c, std::max(hx, hz) + 0.4)) continue;
      SceneObject object;
      object.type = "ceiling light";
      object.position = Vector3d(c.x(), room.ceilingY + 0.015, c.y());
      object.size = Vector3d(2 * hx + 0.04, 0.03, 2 * hz + 0.04);
      object.materials = {"light housing"};
      scene_.objects.push_back(object);
      const int housingM = scene_.addMaterial(plainMaterial("light housing", {0.8, 0.8, 0.8}));
      Primitive housing;
      housing.shape = Shape::Box;
      housing.centre = object.position;
      housing.half = Vector3d(hx + 0.02, 0.015, hz + 0.02);
      housing.material = housingM;
      scene_.addPrimitive(housing);
      Primitive panel;
      panel.shape = Shape::Quad;
      panel.centre = Vector3d(c.x(), room.ceilingY + 0.0305, c.y());
      panel.rotation = frameFromNormal(Vector3d(0, 1, 0), Vector3d::UnitX());
      panel.half = Vector3d(hx, hz, 0);
      panel.material = housingM;
      panel.emission = (warm * radiance).cast<float>();
      scene_.lights.push_back({"ceiling panel", scene_.addPrimitive(panel)});
      break;
    }
  }
}

void RoomBuilder::addDoor() {
  const double width = uniform(rng_, 0.8, 0.95), height = uniform(rng_, 2.0, 2.1);
  Placement at;
  int wall;
  double centre;
  if (!findWallSlot(width + 0.2, 0.9, at, wall, centre)) return;
  claim(wall, centre, width + 0.2, footprint(at, -width / 2 - 0.1, width / 2 + 0.1, 0, 0.9));
  beginObject("door", at, Vector3d(width + 0.2, height + 0.08, 0.04),
              Vector3d(0, -height / 2, 0.02));
  const int panelM =
      material(uniform(rng_, 0, 1) < 0.5 ? randomWoodMaterial(rng_) : randomPaintedMaterial(rng_));
  const int frameM = material(plainMaterial("door frame", {0.7, 0.68, 0.64}));
  const int handleM = material(plainMaterial("handle", {0.5, 0.5, 0.52}));
  addBox(at, {-width / 2, -height, 0}, {width / 2, 0, 0.03}, panelM);
  // Inset panels give the door some relief.
  for (int k = 0; k < 2; ++k) {
    const double top = -height + 0.15 + k * (height - 0.3) / 2;
    addBox(at, {-width / 2 + 0.12, top, 0.03}, {width / 2 - 0.12, top + (height - 0.45) / 2, 0.04},
           panelM);
  }
  addBox(at, {-width / 2 - 0.07, -height - 0.07, 0}, {-width / 2, 0, 0.045}, frameM);
  addBox(at, {width / 2, -height - 0.07, 0}, {width / 2 + 0.07, 0, 0.045}, frameM);
  addBox(at, {-width / 2, -height - 0.07, 0}, {width / 2, -height, 0.045}, frameM);
  addShape(Shape::Sphere, at, {width / 2 - 0.08, -1.0, 0.07}, Vector3d::Constant(0.03), handleM);
  addShape(Shape::Cylinder, at, {width / 2 - 0.08, -1.0, 0.04}, {0.008, 0.012, 0}, handleM,
           Matrix3d(Eigen::AngleAxisd(kPi / 2, Vector3d::UnitX())));
}

void RoomBuilder::addWindow() {
  const Room& room = scene_.room;
  const double width = uniform(rng_, 0.7, 1.8);
  const double sill = uniform(rng_, 0.7, 1.0);
  const double height = std::min(uniform(rng_, 0.9, 1.5), room.floorY - room.ceilingY - sill - 0.2);
  Placement at;
  int wall;
  double centre;
  if (!findWallSlot(width + 0.16, 0.0, at, wall, centre, false)) return;
  walls_[wall].used.push_back({centre - width / 2 - 0.08, centre + width / 2 + 0.08});
  addWindowAt(at, width, height, sill, 3.0, 9.0);
}

// Glass (the emitter, radiance drawn in [radianceLow, radianceHigh]), frame, sill, mullions.
void RoomBuilder::addWindowAt(const Placement& at, double width, double height, double sill,
                              double radianceLow, double radianceHigh) {
  beginObject("window", at, Vector3d(width + 0.16, height + 0.16, 0.05),
              Vector3d(0, -sill - height / 2, 0.025));
  const int frameM = material(uniform(rng_) < 0.7 ? plainMaterial("window frame", {0.8, 0.8, 0.78})
                                                  : randomWoodMaterial(rng_));
  const Vector2d skyRg = uniform2(rng_, Vector2d(0.75, 0.85), Vector2d(0.9, 0.95));
  const Vector3d sky(skyRg.x(), skyRg.y(), 1.0);
  const double radiance = uniform(rng_, radianceLow, radianceHigh);
  Primitive glass;
  glass.shape = Shape::Quad;
  glass.centre = at.origin + at.frame * Vector3d(0, -sill - height / 2, 0.004);
  glass.rotation = at.frame;
  glass.half = Vector3d(width / 2, height / 2, 0);
  glass.material = frameM;
  glass.emission = (sky * radiance).cast<float>();
  scene_.lights.push_back({"window", scene_.addPrimitive(glass)});
  const double f = 0.05;
  addBox(at, {-width / 2 - f, -sill - height - f, 0}, {-width / 2, -sill + f, 0.05}, frameM);
  addBox(at, {width / 2, -sill - height - f, 0}, {width / 2 + f, -sill + f, 0.05}, frameM);
  addBox(at, {-width / 2, -sill - height - f, 0}, {width / 2, -sill - height, 0.05}, frameM);
  addBox(at, {-width / 2 - f - 0.03, -sill, 0}, {width / 2 + f + 0.03, -sill + 0.03, 0.12},
         frameM);  // sill board
  // Mullions cast structured shadows into the room.
  addBox(at, {-0.02, -sill - height, 0.01}, {0.02, -sill, 0.04}, frameM);
  addBox(at, {-width / 2, -sill - height / 2 - 0.02, 0.01},
         {width / 2, -sill - height / 2 + 0.02, 0.04}, frameM);
}

void RoomBuilder::addSmallThing() {
  Placement at;
  const int kind = uniformInt(rng_, 0, 2);
  const double r = kind == 0 ? uniform(rng_, 0.12, 0.18) : uniform(rng_, 0.1, 0.25);
  if (!findFloorSpot(r, r, at, true)) return;
  if (kind == 0) {
    const double h = uniform(rng_, 0.15, 0.2);
    beginObject("bin", at, Vector3d(2 * r, 2 * h, 2 * r), Vector3d(0, -h, 0));
    const int m = material(randomDecorMaterial(rng_));
    addShape(Shape::Cylinder, at, {0, -h, 0}, {r, h, 0}, m);
  } else if (kind == 1) {
    beginObject("ball", at, Vector3d::Constant(2 * r), Vector3d(0, -r, 0));
    const int m = material(randomDecorMaterial(rng_));
    addShape(Shape::Sphere, at, {0, -r, 0}, Vector3d::Constant(r), m);
  } else {
    const double h = uniform(rng_, 0.15, 0.3);
    beginObject("plant", at, Vector3d(2 * r, 2 * h + 1.6 * r, 2 * r), Vector3d(0, -h - 0.8 * r, 0));
    const int pot = material(randomPaintedMaterial(rng_));
    Material leaves = randomFabricMaterial(rng_);
    leaves.name = "foliage";
    leaves.pattern = Pattern::Carpet;
    leaves.base = Vector3d(0.05, uniform(rng_, 0.12, 0.25), 0.04);
    leaves.accent = Vector3d(0.12, 0.3, 0.08);
    const int leafM = material(leaves);
    addShape(Shape::Cylinder, at, {0, -h, 0}, {0.7 * r, h, 0}, pot);
    addShape(Shape::Sphere, at, {0, -2 * h - 0.7 * r, 0}, Vector3d::Constant(r), leafM);
  }
}

void RoomBuilder::addPicture() {
  const double w = uniform(rng_, 0.3, 1.0), h = uniform(rng_, 0.3, 0.8);
  Placement at;
  int wall;
  double centre;
  if (!findWallSlot(w + 0.3, 0.0, at, wall, centre, false)) return;
  walls_[wall].used.push_back({centre - w / 2, centre + w / 2});
  const double bottom = uniform(rng_, 1.2, 1.5);
  if (scene_.room.floorY - scene_.room.ceilingY < bottom + h + 0.2) return;
  beginObject("picture", at, Vector3d(w, h, 0.03), Vector3d(0, -bottom - h / 2, 0.015));
  const int frameM = material(randomWoodMaterial(rng_));
  const int canvasM = material(randomDecorMaterial(rng_));
  addBox(at, {-w / 2, -bottom - h, 0}, {w / 2, -bottom, 0.02}, frameM);
  addBox(at, {-w / 2 + 0.04, -bottom - h + 0.04, 0.02}, {w / 2 - 0.04, -bottom - 0.04, 0.025},
         canvasM);
}

}  // namespace rooms

}  // namespace rig::synth
