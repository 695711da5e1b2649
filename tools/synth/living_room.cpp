// The living-room layouts of `rig synth` (classic, dark, noir): furniture along the walls and on
// the floor, wardrobes, rugs and lamps.
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "tools/synth/room_builder.h"

namespace rig::synth {
namespace rooms {

void RoomBuilder::build() {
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

void RoomBuilder::addRug() {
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

void RoomBuilder::addFurniture() {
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

void RoomBuilder::addBed() {
  const double w = uniform(rng_, 1.0, 1.8), d = 2.05;
  Placement at;
  if (!placeAgainstWall(w, d, at)) return;
  beginObject("bed", at, Vector3d(w, 1.0, d), Vector3d(0, -0.5, d / 2));
  const int frameM = material(randomWoodMaterial(rng_));
  const int sheetM = material(plainMaterial("sheet", Vector3d::Constant(uniform(rng_, 0.6, 0.85))));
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

void RoomBuilder::addSofa() {
  const double w = uniform(rng_, 1.5, 2.4), d = uniform(rng_, 0.8, 0.95);
  Placement at;
  if (!placeAgainstWall(w, d, at)) return;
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

void RoomBuilder::addShelf() {
  const double w = uniform(rng_, 0.6, 1.2), d = uniform(rng_, 0.28, 0.4);
  const double h = uniform(rng_, 1.4, 2.1);
  Placement at;
  if (!placeAgainstWall(w, d, at)) return;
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

void RoomBuilder::addTable(bool freeStanding) {
  const double w = uniform(rng_, 0.8, 1.6), d = uniform(rng_, 0.6, 0.9);
  const double h = uniform(rng_, 0.7, 0.76);
  Placement at;
  double z0 = 0;
  if (freeStanding) {
    if (!findFloorSpot(w / 2, d / 2, at, uniform(rng_) < 0.3)) return;
    z0 = -d / 2;
  } else {
    if (!placeAgainstWall(w, d, at)) return;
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
        addShape(Shape::Cylinder, at, {x, -(h - 0.035) / 2, z}, {0.018, (h - 0.035) / 2, 0}, legM);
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

void RoomBuilder::addCabinet() {
  const double w = uniform(rng_, 0.6, 1.4), d = uniform(rng_, 0.4, 0.55);
  const double h = uniform(rng_, 0.7, 1.1);
  Placement at;
  if (!placeAgainstWall(w, d, at)) return;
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
    addBox(at, {-w / 2 + 0.01, top + 0.006, d - 0.015}, {w / 2 - 0.01, top + dh - 0.006, d + 0.005},
           frontM);
    addShape(Shape::Sphere, at, {0, top + dh / 2, d + 0.02}, Vector3d::Constant(0.015), knobM);
  }
}

// A tall cabinet with 1-5 door panels, as in fitted bedrooms and kitchens: the large flat
// lacquered fronts that lrg360's bedroom has and the other pieces here are too small to give.
void RoomBuilder::addWardrobe() {
  const double roomHeight = scene_.room.floorY - scene_.room.ceilingY;
  const double w = uniform(rng_, 0.8, 2.4), d = uniform(rng_, 0.5, 0.62);
  const double h = uniform(rng_) < 0.5 ? roomHeight - 0.004 : uniform(rng_, 1.9, roomHeight - 0.1);
  Placement at;
  if (!placeAgainstWall(w, d, at)) return;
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

void RoomBuilder::addChair() {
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

void RoomBuilder::addFloorLamp() {
  Placement at;
  if (!findFloorSpot(0.2, 0.2, at, true)) return;
  const double h = uniform(rng_, 1.3, 1.7);
  beginObject("floor lamp", at, Vector3d(0.3, h + 0.12, 0.3), Vector3d(0, -(h + 0.12) / 2, 0));
  const int m = material(plainMaterial("lamp metal", Vector3d::Constant(uniform(rng_, 0.1, 0.6))));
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

}  // namespace rooms

std::unique_ptr<Scene> generateRoom(uint32_t seed, double /*baseline*/, int wardrobes) {
  auto scene = std::make_unique<Scene>();
  rooms::RoomBuilder(*scene, seed, wardrobes).build();
  scene->finalize();
  return scene;
}

}  // namespace rig::synth
