// Procedural room layout for `rig synth`: shell, doors, windows, lights and furniture from a seed.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include <Eigen/Geometry>

#include "tools/synth/scene.h"

namespace rig::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCameraClearance = 0.6;  // horizontal metres kept free around the rig axis

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// A local frame on the floor: x along, y down (world y), z away from the wall into the room.
struct Placement {
  Vector3d origin = Vector3d::Zero();
  Matrix3d frame = Matrix3d::Identity();
};

struct Footprint {
  Vector2d low, high;
  bool overlaps(const Footprint& o, double gap) const {
    return low.x() < o.high.x() + gap && o.low.x() < high.x() + gap && low.y() < o.high.y() + gap &&
           o.low.y() < high.y() + gap;
  }
};

struct Wall {
  Vector2d start, end, inward;
  double length = 0.0;
  std::vector<std::pair<double, double>> used;  // occupied intervals along the wall, metres
};

Matrix3d yawFrame(double yaw) {
  // Rotation about the vertical axis: local z = (sin yaw, 0, cos yaw).
  Matrix3d r;
  r << std::cos(yaw), 0, std::sin(yaw), 0, 1, 0, -std::sin(yaw), 0, std::cos(yaw);
  return r;
}

class RoomBuilder {
 public:
  RoomBuilder(Scene& scene, uint32_t seed, int wardrobes)
      : scene_(scene), rng_(seed), wardrobes_(wardrobes) {}

  void build() {
    buildShell(false);
    addCeilingLights();
    if (uniform(rng_) < 0.85) addDoor();
    const int windows = uniformInt(rng_, 0, 2);
    for (int i = 0; i < windows; ++i) addWindow();
    if (uniform(rng_) < 0.6) addRug();
    // Before the other furniture, which would otherwise leave them no wall.
    for (int i = 0; i < wardrobes_; ++i) addWardrobe();
    // Bigger rooms get more furniture so they do not look empty.
    const double area = scene_.room.extent.x() * scene_.room.extent.y();
    const int pieces = uniformInt(rng_, 4, 8) + static_cast<int>(area / 10.0);
    for (int i = 0; i < pieces; ++i) addFurniture();
    const int small = uniformInt(rng_, 1, 4);
    for (int i = 0; i < small; ++i) addSmallThing();
    const int pictures = uniformInt(rng_, 0, 3);
    for (int i = 0; i < pictures; ++i) addPicture();
    int lamps = scene_.lights.size() < 3 ? uniformInt(rng_, 1, 2) : uniformInt(rng_, 0, 1);
    for (int i = 0; i < lamps; ++i) addFloorLamp();
  }

  // A classroom: a large box room, a board on one wall, tall windows along the next one, a
  // wooden dado, rows of school desks with chairs facing the board, pendant globes. Why: rooms
  // full of one mid-tone wood under strong window light (lrg360's classroom) are what the
  // living-room styles lack, and nets tuned on dark rooms darken exactly that wood.
  void buildClassroom() {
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

 private:
  // --- helpers ---------------------------------------------------------------------------
  void beginObject(const std::string& type, const Placement& at, const Vector3d& size,
                   const Vector3d& localCentre) {
    SceneObject object;
    object.type = type;
    object.position = at.origin + at.frame * localCentre;
    object.size = size;
    object.yawDegrees = std::atan2(at.frame(0, 2), at.frame(2, 2)) * 180.0 / kPi;
    scene_.objects.push_back(object);
  }
  int material(const Material& m) {
    scene_.objects.back().materials.push_back(m.name);
    return scene_.addMaterial(m);
  }
  int addShape(Shape shape, const Placement& at, const Vector3d& centre, const Vector3d& half,
               int materialIndex, const Matrix3d& localRotation = Matrix3d::Identity()) {
    Primitive p;
    p.shape = shape;
    p.centre = at.origin + at.frame * centre;
    p.rotation = at.frame * localRotation;
    p.half = half;
    p.material = materialIndex;
    return scene_.addPrimitive(p);
  }
  // Box from local min/max corners.
  int addBox(const Placement& at, const Vector3d& low, const Vector3d& high, int materialIndex) {
    return addShape(Shape::Box, at, 0.5 * (low + high), 0.5 * (high - low), materialIndex);
  }
  Footprint footprint(const Placement& at, double xLow, double xHigh, double zLow,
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
  bool footprintFree(const Footprint& f) const {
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
  Placement wallPlacement(const Wall& wall, double along) const {
    const Vector2d p = wall.start + (wall.end - wall.start) / wall.length * along;
    const Vector3d inward(wall.inward.x(), 0.0, wall.inward.y());
    Placement at;
    at.frame = frameFromNormal(inward, Vector3d::UnitY().cross(inward));
    // frameFromNormal makes y = z x x; with x = y_world x z this is +y (down).
    at.origin = Vector3d(p.x(), scene_.room.floorY, p.y()) + 0.005 * inward;
    return at;
  }
  bool wallFree(const Wall& wall, double a, double b) const {
    if (a < 0.05 || b > wall.length - 0.05) return false;
    for (const auto& u : wall.used) {
      if (a < u.second + 0.1 && u.first < b + 0.1) return false;
    }
    return true;
  }
  // Finds a wall slot of `width` whose footprint (depth into the room) is free.
  bool findWallSlot(double width, double depth, Placement& at, int& wallIndex, double& centre,
                    bool needFloor = true) {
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
  void claim(int wall, double centre, double width, const Footprint& f) {
    walls_[wall].used.push_back({centre - width / 2, centre + width / 2});
    occupied_.push_back(f);
  }
  bool findFloorSpot(double halfX, double halfZ, Placement& at, bool anyYaw) {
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
  void buildShell(bool classroom) {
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

  void addCeilingLights() {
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

  void addDoor() {
    const double width = uniform(rng_, 0.8, 0.95), height = uniform(rng_, 2.0, 2.1);
    Placement at;
    int wall;
    double centre;
    if (!findWallSlot(width + 0.2, 0.9, at, wall, centre)) return;
    claim(wall, centre, width + 0.2, footprint(at, -width / 2 - 0.1, width / 2 + 0.1, 0, 0.9));
    beginObject("door", at, Vector3d(width + 0.2, height + 0.08, 0.04),
                Vector3d(0, -height / 2, 0.02));
    const int panelM = material(uniform(rng_, 0, 1) < 0.5 ? randomWoodMaterial(rng_)
                                                          : randomPaintedMaterial(rng_));
    const int frameM = material(plainMaterial("door frame", {0.7, 0.68, 0.64}));
    const int handleM = material(plainMaterial("handle", {0.5, 0.5, 0.52}));
    addBox(at, {-width / 2, -height, 0}, {width / 2, 0, 0.03}, panelM);
    // Inset panels give the door some relief.
    for (int k = 0; k < 2; ++k) {
      const double top = -height + 0.15 + k * (height - 0.3) / 2;
      addBox(at, {-width / 2 + 0.12, top, 0.03},
             {width / 2 - 0.12, top + (height - 0.45) / 2, 0.04}, panelM);
    }
    addBox(at, {-width / 2 - 0.07, -height - 0.07, 0}, {-width / 2, 0, 0.045}, frameM);
    addBox(at, {width / 2, -height - 0.07, 0}, {width / 2 + 0.07, 0, 0.045}, frameM);
    addBox(at, {-width / 2, -height - 0.07, 0}, {width / 2, -height, 0.045}, frameM);
    addShape(Shape::Sphere, at, {width / 2 - 0.08, -1.0, 0.07}, Vector3d::Constant(0.03), handleM);
    addShape(Shape::Cylinder, at, {width / 2 - 0.08, -1.0, 0.04}, {0.008, 0.012, 0}, handleM,
             Matrix3d(Eigen::AngleAxisd(kPi / 2, Vector3d::UnitX())));
  }

  void addWindow() {
    const Room& room = scene_.room;
    const double width = uniform(rng_, 0.7, 1.8);
    const double sill = uniform(rng_, 0.7, 1.0);
    const double height =
        std::min(uniform(rng_, 0.9, 1.5), room.floorY - room.ceilingY - sill - 0.2);
    Placement at;
    int wall;
    double centre;
    if (!findWallSlot(width + 0.16, 0.0, at, wall, centre, false)) return;
    walls_[wall].used.push_back({centre - width / 2 - 0.08, centre + width / 2 + 0.08});
    addWindowAt(at, width, height, sill, 3.0, 9.0);
  }

  // Glass (the emitter, radiance drawn in [radianceLow, radianceHigh]), frame, sill, mullions.
  void addWindowAt(const Placement& at, double width, double height, double sill,
                   double radianceLow, double radianceHigh) {
    beginObject("window", at, Vector3d(width + 0.16, height + 0.16, 0.05),
                Vector3d(0, -sill - height / 2, 0.025));
    const int frameM =
        material(uniform(rng_) < 0.7 ? plainMaterial("window frame", {0.8, 0.8, 0.78})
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

  // --- classroom pieces --------------------------------------------------------------------
  void paintClassroomShell() {
    // Cream or pale paint (lrg360's classroom: linear 0.3-0.4), dark or mid wooden boards.
    const Vector3d cream = uniform3(rng_, Vector3d(0.3, 0.28, 0.2), Vector3d(0.7, 0.65, 0.55));
    scene_.materials[0] = makeMaterial("classroom paint", Pattern::Paint, cream, cream, 1, rng_);
    const Vector3d brown = Vector3d(0.1, 0.065, 0.04) * uniform(rng_, 0.4, 2.5);
    scene_.materials[1] =
        makeMaterial("classroom boards", Pattern::Planks, brown, brown * uniform(rng_, 0.5, 0.8),
                     uniform(rng_, 0.08, 0.2), rng_);
    const Vector3d pale = uniform3(rng_, Vector3d(0.45, 0.43, 0.38), Vector3d(0.75, 0.73, 0.68));
    scene_.materials[2] = makeMaterial("classroom ceiling", Pattern::Paint, pale, pale, 1, rng_);
    scene_.objects.front().materials = {scene_.materials[0].name, scene_.materials[1].name,
                                        scene_.materials[2].name};
  }

  // Warm mid-tone wood, as school desks and chairs are (lrg360's: linear about 0.25 / 0.17 / 0.08).
  Material classroomWood() {
    const Vector3d hue(1.0, uniform(rng_, 0.65, 0.85), uniform(rng_, 0.35, 0.6));
    const Vector3d base = uniform(rng_, 0.15, 0.6) * hue;
    return makeMaterial("desk wood", Pattern::Wood, base, base * uniform(rng_, 0.6, 0.85),
                        uniform(rng_, 0.008, 0.025), rng_);
  }

  // Wooden or painted panelling on every wall up to `height`, in front of the skirting.
  void addDado(double height) {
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

  void addBoard(int wallIndex) {
    const Wall& wall = walls_[wallIndex];
    const double width = std::min(uniform(rng_, 2.4, 4.0), wall.length - 1.2);
    const double height = uniform(rng_, 1.0, 1.25), bottom = uniform(rng_, 0.85, 0.95);
    const double centre = wall.length / 2 + uniform(rng_, -0.3, 0.3);
    if (scene_.room.floorY - scene_.room.ceilingY < bottom + height + 0.3) return;
    walls_[wallIndex].used.push_back({centre - width / 2 - 0.05, centre + width / 2 + 0.05});
    const Placement at = wallPlacement(wall, centre);
    beginObject("board", at, Vector3d(width + 0.1, height + 0.1, 0.04),
                Vector3d(0, -bottom - height / 2, 0.02));
    const Vector3d slate =
        uniform(rng_) < 0.5 ? uniform3(rng_, Vector3d(0.02, 0.04, 0.03), Vector3d(0.05, 0.1, 0.07))
                            : Vector3d::Constant(uniform(rng_, 0.02, 0.08));
    const int boardM = material(plainMaterial("blackboard", slate));
    const int frameM = material(classroomWood());
    addBox(at, {-width / 2 - 0.05, -bottom - height - 0.05, 0.018},
           {width / 2 + 0.05, -bottom + 0.05, 0.035}, frameM);
    addBox(at, {-width / 2, -bottom - height, 0.035}, {width / 2, -bottom, 0.04}, boardM);
    addBox(at, {-width / 2, -bottom + 0.02, 0.035}, {width / 2, -bottom + 0.04, 0.09}, frameM);
  }

  // 2-4 tall windows spread along one wall, brighter than a living room's.
  void addClassroomWindows(int wallIndex, double sill) {
    const Wall& wall = walls_[wallIndex];
    const Room& room = scene_.room;
    const int count = std::clamp(static_cast<int>(wall.length / 2.2), 2, 4);
    const double width = std::min(uniform(rng_, 1.0, 1.6), wall.length / count - 0.4);
    const double height =
        std::min(uniform(rng_, 1.4, 2.2), room.floorY - room.ceilingY - sill - 0.2);
    for (int k = 0; k < count; ++k) {
      const double centre = wall.length * (k + 0.5) / count;
      if (!wallFree(wall, centre - width / 2 - 0.08, centre + width / 2 + 0.08)) continue;
      walls_[wallIndex].used.push_back({centre - width / 2 - 0.08, centre + width / 2 + 0.08});
      addWindowAt(wallPlacement(wall, centre), width, height, sill, 5.0, 14.0);
    }
  }

  // Rows of desks with chairs behind them, facing the board; places that are not free (the
  // rig's clearance, the door's swing) are left empty.
  void addDeskRows(int boardWallIndex) {
    const Wall& board = walls_[boardWallIndex];
    const Vector2d inward = board.inward, along = (board.end - board.start) / board.length;
    const double yaw = std::atan2(-inward.x(), -inward.y());  // local z faces the board
    const double rowGap = uniform(rng_, 1.0, 1.3), columnGap = uniform(rng_, 1.0, 1.45);
    const double first = uniform(rng_, 1.8, 2.5);
    const double w = uniform(rng_, 0.6, 0.75), d = uniform(rng_, 0.42, 0.52);
    const double h = uniform(rng_, 0.72, 0.78);
    const Material wood = classroomWood();
    const Material metal =
        plainMaterial("desk frame", Vector3d::Constant(uniform(rng_, 0.25, 0.6)));
    const double across = board.length;
    const double depth = std::fabs((scene_.room.extent.x() * along.y())) +
                         std::fabs((scene_.room.extent.y() * along.x()));
    for (double row = first; row < depth - 0.9; row += rowGap) {
      for (double column = 0.7; column < across - 0.6; column += columnGap) {
        const Vector2d spot = board.start + along * (column + uniform(rng_, -0.08, 0.08)) +
                              inward * (row + uniform(rng_, -0.08, 0.08));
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
  void addSchoolDesk(const Placement& at, double w, double d, double h, const Material& wood,
                     const Material& metal) {
    beginObject("school desk", at, Vector3d(w, h, d + 0.62),
                Vector3d(0, -h / 2, (d / 2 - 0.62) / 2));
    const int woodM = material(wood), metalM = material(metal);
    addBox(at, {-w / 2, -h, -d / 2}, {w / 2, -h + 0.025, d / 2}, woodM);
    addBox(at, {-w / 2 + 0.04, -h + 0.14, -d / 2 + 0.05}, {w / 2 - 0.04, -h + 0.15, d / 2 - 0.03},
           metalM);
    for (double x : {-w / 2 + 0.04, w / 2 - 0.04}) {
      for (double z : {-d / 2 + 0.05, d / 2 - 0.05}) {
        addShape(Shape::Cylinder, at, {x, -(h - 0.025) / 2, z}, {0.012, (h - 0.025) / 2, 0},
                 metalM);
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
  void addPendantLamps() {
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

  void addRug() {
    const double hx = uniform(rng_, 0.6, 1.4), hz = uniform(rng_, 0.5, 1.0);
    const Room& room = scene_.room;
    for (int attempt = 0; attempt < 30; ++attempt) {
      const Vector2d c = uniform2(rng_, bounds_.first, bounds_.second);
      if (!room.containsPlan(c, std::max(hx, hz) + 0.1)) continue;
      Placement at;
      at.origin = Vector3d(c.x(), room.floorY, c.y());
      beginObject("rug", at, Vector3d(2 * hx, 0.01, 2 * hz), Vector3d(0, -0.005, 0));
      const int m =
          material(uniform(rng_) < 0.5 ? randomFabricMaterial(rng_) : randomDecorMaterial(rng_));
      addBox(at, {-hx, -0.008, -hz}, {hx, 0, hz}, m);
      return;
    }
  }

  void addFurniture() {
    switch (uniformInt(rng_, 0, 6)) {
      case 0:
        addBed();
        break;
      case 1:
        addSofa();
        break;
      case 2:
        addShelf();
        break;
      case 3:
        addTable(uniform(rng_) < 0.5);
        break;
      case 4:
        addCabinet();
        break;
      case 5:
        addChair();
        break;
      default:
        addTable(true);
        break;
    }
  }

  void addBed() {
    const double w = uniform(rng_, 1.0, 1.8), d = 2.05;
    Placement at;
    int wall;
    double centre;
    if (!findWallSlot(w, d, at, wall, centre)) return;
    claim(wall, centre, w, footprint(at, -w / 2, w / 2, 0, d));
    beginObject("bed", at, Vector3d(w, 1.0, d), Vector3d(0, -0.5, d / 2));
    const int frameM = material(randomWoodMaterial(rng_));
    const int sheetM =
        material(plainMaterial("sheet", Vector3d::Constant(uniform(rng_, 0.6, 0.85))));
    const int blanketM = material(randomFabricMaterial(rng_));
    const int pillowM = material(randomFabricMaterial(rng_));
    addBox(at, {-w / 2, -0.3, 0.06}, {w / 2, -0.06, d}, frameM);
    for (double x : {-w / 2 + 0.04, w / 2 - 0.04}) {
      addBox(at, {x - 0.04, -0.06, d - 0.08}, {x + 0.04, 0, d}, frameM);
      addBox(at, {x - 0.04, -0.06, 0.06}, {x + 0.04, 0, 0.14}, frameM);
    }
    addBox(at, {-w / 2 + 0.02, -0.52, 0.08}, {w / 2 - 0.02, -0.3, d - 0.02}, sheetM);
    addBox(at, {-w / 2 - 0.01, -0.55, 0.7}, {w / 2 + 0.01, -0.42, d + 0.01}, blanketM);
    addBox(at, {-w / 2, -1.0, 0}, {w / 2, 0, 0.06}, frameM);
    const int pillows = w > 1.3 ? 2 : 1;
    for (int k = 0; k < pillows; ++k) {
      const double x0 = -w / 2 + 0.08 + k * (w - 0.16) / pillows;
      addBox(at, {x0, -0.64, 0.12}, {x0 + (w - 0.16) / pillows - 0.06, -0.52, 0.55}, pillowM);
    }
  }

  void addSofa() {
    const double w = uniform(rng_, 1.5, 2.4), d = uniform(rng_, 0.8, 0.95);
    Placement at;
    int wall;
    double centre;
    if (!findWallSlot(w, d, at, wall, centre)) return;
    claim(wall, centre, w, footprint(at, -w / 2, w / 2, 0, d));
    beginObject("sofa", at, Vector3d(w, 0.85, d), Vector3d(0, -0.425, d / 2));
    const int fabricM = material(randomFabricMaterial(rng_));
    const int cushionM = uniform(rng_) < 0.5 ? fabricM : material(randomFabricMaterial(rng_));
    const int legM = material(randomWoodMaterial(rng_));
    const double arm = 0.16;
    addBox(at, {-w / 2, -0.42, 0}, {w / 2, -0.1, d}, fabricM);
    addBox(at, {-w / 2, -0.85, 0}, {w / 2, -0.42, 0.22}, fabricM);
    addBox(at, {-w / 2, -0.62, 0}, {-w / 2 + arm, -0.42, d}, fabricM);
    addBox(at, {w / 2 - arm, -0.62, 0}, {w / 2, -0.42, d}, fabricM);
    const int seats = w > 2.0 ? 3 : 2;
    const double seatW = (w - 2 * arm) / seats;
    for (int k = 0; k < seats; ++k) {
      const double x0 = -w / 2 + arm + k * seatW;
      addBox(at, {x0 + 0.005, -0.54, 0.22}, {x0 + seatW - 0.005, -0.42, d - 0.02}, cushionM);
    }
    for (double x : {-w / 2 + 0.06, w / 2 - 0.06}) {
      for (double z : {0.06, d - 0.06}) {
        addShape(Shape::Cylinder, at, {x, -0.05, z}, {0.025, 0.05, 0}, legM);
      }
    }
  }

  void addShelf() {
    const double w = uniform(rng_, 0.6, 1.2), d = uniform(rng_, 0.28, 0.4);
    const double h = uniform(rng_, 1.4, 2.1);
    Placement at;
    int wall;
    double centre;
    if (!findWallSlot(w, d, at, wall, centre)) return;
    claim(wall, centre, w, footprint(at, -w / 2, w / 2, 0, d));
    beginObject("bookshelf", at, Vector3d(w, h, d), Vector3d(0, -h / 2, d / 2));
    const int woodM =
        material(uniform(rng_) < 0.7 ? randomWoodMaterial(rng_) : randomPaintedMaterial(rng_));
    std::vector<int> bookM;
    for (int k = 0; k < 5; ++k) {
      bookM.push_back(material(k % 2 ? randomDecorMaterial(rng_) : randomFabricMaterial(rng_)));
    }
    const double t = 0.02;
    addBox(at, {-w / 2, -h, 0}, {-w / 2 + t, 0, d}, woodM);
    addBox(at, {w / 2 - t, -h, 0}, {w / 2, 0, d}, woodM);
    addBox(at, {-w / 2 + t, -h, 0}, {w / 2 - t, 0, 0.01}, woodM);
    const int shelves = std::max(3, static_cast<int>(h / 0.36));
    const double gap = (h - t) / shelves;
    for (int s = 0; s <= shelves; ++s) {
      const double y = -s * gap;
      addBox(at, {-w / 2 + t, y - t, 0.01}, {w / 2 - t, y, d}, woodM);
      if (s == shelves) break;
      // Books leaning left to right on this shelf, with gaps.
      double x = -w / 2 + t + 0.01;
      while (true) {
        const double bw = uniform(rng_, 0.018, 0.05), bh = uniform(rng_, 0.6, 0.9) * (gap - t);
        const double bd = uniform(rng_, 0.6, 0.9) * (d - 0.02);
        if (x + bw > w / 2 - t - 0.01) break;
        if (uniform(rng_) < 0.85) {
          addBox(at, {x, y - t - bh, 0.02}, {x + bw, y - t, 0.02 + bd},
                 bookM[uniformInt(rng_, 0, 4)]);
        } else {
          x += uniform(rng_, 0.03, 0.12);
        }
        x += bw + 0.002;
      }
    }
  }

  void addTable(bool freeStanding) {
    const double w = uniform(rng_, 0.8, 1.6), d = uniform(rng_, 0.6, 0.9);
    const double h = uniform(rng_, 0.7, 0.76);
    Placement at;
    double z0 = 0;
    if (freeStanding) {
      if (!findFloorSpot(w / 2, d / 2, at, uniform(rng_) < 0.3)) return;
      z0 = -d / 2;
    } else {
      int wall;
      double centre;
      if (!findWallSlot(w, d, at, wall, centre)) return;
      claim(wall, centre, w, footprint(at, -w / 2, w / 2, 0, d));
    }
    beginObject(freeStanding ? "table" : "desk", at, Vector3d(w, h, d),
                Vector3d(0, -h / 2, z0 + d / 2));
    const int topM =
        material(uniform(rng_) < 0.75 ? randomWoodMaterial(rng_) : randomPaintedMaterial(rng_));
    const int legM =
        uniform(rng_) < 0.5 ? topM : material(plainMaterial("metal", {0.15, 0.15, 0.16}));
    addBox(at, {-w / 2, -h, z0}, {w / 2, -h + 0.035, z0 + d}, topM);
    const bool round = uniform(rng_) < 0.5;
    for (double x : {-w / 2 + 0.05, w / 2 - 0.05}) {
      for (double z : {z0 + 0.05, z0 + d - 0.05}) {
        if (round) {
          addShape(Shape::Cylinder, at, {x, -(h - 0.035) / 2, z}, {0.018, (h - 0.035) / 2, 0},
                   legM);
        } else {
          addBox(at, {x - 0.02, -h + 0.035, z - 0.02}, {x + 0.02, 0, z + 0.02}, legM);
        }
      }
    }
    // Things on the table.
    const int things = uniformInt(rng_, 0, 3);
    for (int k = 0; k < things; ++k) {
      const double x = uniform(rng_, -w / 2 + 0.15, w / 2 - 0.15);
      const double z = uniform(rng_, z0 + 0.15, z0 + d - 0.15);
      const double y = -h;
      const int m = material(randomDecorMaterial(rng_));
      switch (uniformInt(rng_, 0, 3)) {
        case 0: {
          const double r = uniform(rng_, 0.04, 0.08), hh = uniform(rng_, 0.06, 0.15);
          addShape(Shape::Cylinder, at, {x, y - hh, z}, {r, hh, 0}, m);
          break;
        }
        case 1: {
          const double r = uniform(rng_, 0.05, 0.1);
          addShape(Shape::Sphere, at, {x, y - r, z}, Vector3d::Constant(r), m);
          break;
        }
        case 2:
          addShape(Shape::Box, at, {x, y - 0.02, z}, {0.12, 0.02, 0.09}, m,
                   yawFrame(uniform(rng_, 0, kPi)));
          break;
        default: {
          // A table lamp: stand and glowing globe.
          addShape(Shape::Cylinder, at, {x, y - 0.15, z}, {0.012, 0.15, 0}, m);
          addShape(Shape::Cylinder, at, {x, y - 0.008, z}, {0.07, 0.008, 0}, m);
          Primitive globe;
          globe.shape = Shape::Sphere;
          globe.centre = at.origin + at.frame * Vector3d(x, y - 0.38, z);
          globe.half = Vector3d::Constant(0.08);
          globe.material = m;
          globe.emission = (Vector3d(1.0, 0.8, 0.55) * uniform(rng_, 8.0, 20.0)).cast<float>();
          scene_.lights.push_back({"lamp", scene_.addPrimitive(globe)});
          break;
        }
      }
    }
  }

  void addCabinet() {
    const double w = uniform(rng_, 0.6, 1.4), d = uniform(rng_, 0.4, 0.55);
    const double h = uniform(rng_, 0.7, 1.1);
    Placement at;
    int wall;
    double centre;
    if (!findWallSlot(w, d, at, wall, centre)) return;
    claim(wall, centre, w, footprint(at, -w / 2, w / 2, 0, d));
    beginObject("cabinet", at, Vector3d(w, h, d), Vector3d(0, -h / 2, d / 2));
    const int bodyM =
        material(uniform(rng_) < 0.5 ? randomWoodMaterial(rng_) : randomPaintedMaterial(rng_));
    const int frontM = uniform(rng_) < 0.5 ? bodyM : material(randomPaintedMaterial(rng_));
    const int knobM = material(plainMaterial("knob", {0.55, 0.5, 0.4}));
    addBox(at, {-w / 2, -h + 0.02, 0}, {w / 2, -0.08, d - 0.015}, bodyM);
    addBox(at, {-w / 2 - 0.01, -h, 0}, {w / 2 + 0.01, -h + 0.02, d + 0.01}, bodyM);
    addBox(at, {-w / 2 + 0.03, -0.08, 0.03}, {w / 2 - 0.03, 0, d - 0.03}, bodyM);
    const int drawers = uniformInt(rng_, 2, 4);
    const double dh = (h - 0.1) / drawers;
    for (int k = 0; k < drawers; ++k) {
      const double top = -h + 0.02 + k * dh;
      addBox(at, {-w / 2 + 0.01, top + 0.006, d - 0.015},
             {w / 2 - 0.01, top + dh - 0.006, d + 0.005}, frontM);
      addShape(Shape::Sphere, at, {0, top + dh / 2, d + 0.02}, Vector3d::Constant(0.015), knobM);
    }
  }

  // A tall cabinet with 1-5 door panels, as in fitted bedrooms and kitchens: the large flat
  // lacquered fronts that lrg360's bedroom has and the other pieces here are too small to give.
  void addWardrobe() {
    const double roomHeight = scene_.room.floorY - scene_.room.ceilingY;
    const double w = uniform(rng_, 0.8, 2.4), d = uniform(rng_, 0.5, 0.62);
    const double h =
        uniform(rng_) < 0.5 ? roomHeight - 0.004 : uniform(rng_, 1.9, roomHeight - 0.1);
    Placement at;
    int wall;
    double centre;
    if (!findWallSlot(w, d, at, wall, centre)) return;
    claim(wall, centre, w, footprint(at, -w / 2, w / 2, 0, d));
    beginObject("wardrobe", at, Vector3d(w, h, d), Vector3d(0, -h / 2, d / 2));
    const int bodyM = material(randomPaintedMaterial(rng_));
    const int frontM = uniform(rng_) < 0.7 ? bodyM : material(randomPaintedMaterial(rng_));
    const int handleM =
        material(plainMaterial("handle", Vector3d::Constant(uniform(rng_, 0.3, 0.6))));
    addBox(at, {-w / 2, -h, 0}, {w / 2, -0.06, d - 0.02}, bodyM);
    addBox(at, {-w / 2 + 0.02, -0.06, 0.02}, {w / 2 - 0.02, 0, d - 0.04}, bodyM);  // plinth
    const int doors = std::clamp(static_cast<int>(std::lround(w / uniform(rng_, 0.4, 0.6))), 1, 5);
    const double dw = w / doors;
    const bool handles = uniform(rng_) < 0.6;
    for (int k = 0; k < doors; ++k) {
      const double x0 = -w / 2 + k * dw;
      addBox(at, {x0 + 0.003, -h + 0.01, d - 0.02}, {x0 + dw - 0.003, -0.065, d}, frontM);
      if (!handles) continue;
      const double hx = k % 2 == 0 ? x0 + dw - 0.05 : x0 + 0.05;
      addBox(at, {hx - 0.008, -1.25, d}, {hx + 0.008, -0.85, d + 0.025}, handleM);
    }
  }

  void addChair() {
    const double s = uniform(rng_, 0.4, 0.5), h = uniform(rng_, 0.42, 0.48);
    Placement at;
    if (!findFloorSpot(s / 2 + 0.02, s / 2 + 0.02, at, true)) return;
    beginObject("chair", at, Vector3d(s, h + 0.45, s), Vector3d(0, -(h + 0.45) / 2, 0));
    const int m =
        material(uniform(rng_) < 0.6 ? randomWoodMaterial(rng_) : randomPaintedMaterial(rng_));
    addBox(at, {-s / 2, -h, -s / 2}, {s / 2, -h + 0.03, s / 2}, m);
    for (double x : {-s / 2 + 0.03, s / 2 - 0.03}) {
      for (double z : {-s / 2 + 0.03, s / 2 - 0.03}) {
        addBox(at, {x - 0.015, -h + 0.03, z - 0.015}, {x + 0.015, 0, z + 0.015}, m);
      }
      addBox(at, {x - 0.015, -h - 0.45, -s / 2}, {x + 0.015, -h, -s / 2 + 0.03}, m);
    }
    addBox(at, {-s / 2, -h - 0.45, -s / 2}, {s / 2, -h - 0.3, -s / 2 + 0.025}, m);
  }

  void addSmallThing() {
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
      beginObject("plant", at, Vector3d(2 * r, 2 * h + 1.6 * r, 2 * r),
                  Vector3d(0, -h - 0.8 * r, 0));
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

  void addPicture() {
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

  void addFloorLamp() {
    Placement at;
    if (!findFloorSpot(0.2, 0.2, at, true)) return;
    const double h = uniform(rng_, 1.3, 1.7);
    beginObject("floor lamp", at, Vector3d(0.3, h + 0.12, 0.3), Vector3d(0, -(h + 0.12) / 2, 0));
    const int m =
        material(plainMaterial("lamp metal", Vector3d::Constant(uniform(rng_, 0.1, 0.6))));
    addShape(Shape::Cylinder, at, {0, -0.015, 0}, {0.15, 0.015, 0}, m);
    addShape(Shape::Cylinder, at, {0, -h / 2, 0}, {0.015, h / 2 - 0.03, 0}, m);
    Primitive globe;
    globe.shape = Shape::Sphere;
    globe.centre = at.origin + Vector3d(0, -h - 0.1, 0);
    globe.half = Vector3d::Constant(0.12);
    globe.material = m;
    globe.emission = (Vector3d(1.0, 0.82, 0.6) * uniform(rng_, 6.0, 15.0)).cast<float>();
    scene_.lights.push_back({"lamp", scene_.addPrimitive(globe)});
  }

  Scene& scene_;
  std::mt19937 rng_;
  int wardrobes_;
  std::vector<Wall> walls_;
  std::vector<Footprint> occupied_;
  std::pair<Vector2d, Vector2d> bounds_;
};

}  // namespace

std::unique_ptr<Scene> generateRoom(uint32_t seed, double /*baseline*/, int wardrobes) {
  auto scene = std::make_unique<Scene>();
  RoomBuilder(*scene, seed, wardrobes).build();
  scene->finalize();
  return scene;
}

std::unique_ptr<Scene> generateClassroom(uint32_t seed, double /*baseline*/) {
  auto scene = std::make_unique<Scene>();
  RoomBuilder(*scene, seed, 0).buildClassroom();
  scene->finalize();
  return scene;
}

}  // namespace rig::synth
