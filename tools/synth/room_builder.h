// The procedural room builder behind `rig synth`'s layouts: one RoomBuilder holds the scene
// being built, the random stream and what is taken (walls, floor), and lays out a room from a
// seed. Its pieces are split by purpose: room_builder.cpp (placement helpers, the shell, doors,
// windows, lights, pictures), living_room.cpp (the living-room styles' furniture) and
// classroom.cpp (the classroom style). Internal to tools/synth.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "tools/synth/scene.h"

namespace rig::synth::rooms {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kCameraClearance = 0.6;  // horizontal metres kept free around the rig axis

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

inline Matrix3d yawFrame(double yaw) {
  // Rotation about the vertical axis: local z = (sin yaw, 0, cos yaw).
  Matrix3d r;
  r << std::cos(yaw), 0, std::sin(yaw), 0, 1, 0, -std::sin(yaw), 0, std::cos(yaw);
  return r;
}

class RoomBuilder {
 public:
  RoomBuilder(Scene& scene, uint32_t seed, int wardrobes)
      : scene_(scene), rng_(seed), wardrobes_(wardrobes) {}
  void build();
  // A classroom: a large box room, a board on one wall, tall windows along the next one, a
  // wooden dado, rows of school desks with chairs facing the board, pendant globes. Why: rooms
  // full of one mid-tone wood under strong window light (lrg360's classroom) are what the
  // living-room styles lack, and nets tuned on dark rooms darken exactly that wood.
  void buildClassroom();

 private:
  // --- helpers ---------------------------------------------------------------------------
  void beginObject(const std::string& type, const Placement& at, const Vector3d& size,
                   const Vector3d& localCentre);
  int material(const Material& m);
  int addShape(Shape shape, const Placement& at, const Vector3d& centre, const Vector3d& half,
               int materialIndex, const Matrix3d& localRotation = Matrix3d::Identity());
  // Box from local min/max corners.
  int addBox(const Placement& at, const Vector3d& low, const Vector3d& high, int materialIndex);
  Footprint footprint(const Placement& at, double xLow, double xHigh, double zLow,
                      double zHigh) const;
  bool footprintFree(const Footprint& f) const;
  Placement wallPlacement(const Wall& wall, double along) const;
  bool wallFree(const Wall& wall, double a, double b) const;
  // Finds a wall slot of `width` whose footprint (depth into the room) is free.
  bool findWallSlot(double width, double depth, Placement& at, int& wallIndex, double& centre,
                    bool needFloor = true);
  void claim(int wall, double centre, double width, const Footprint& f);
  // A free wall slot for a piece `width` wide and `depth` deep, taken (the wall interval and the
  // floor in front of it); false when there is none.
  bool placeAgainstWall(double width, double depth, Placement& at);
  bool findFloorSpot(double halfX, double halfZ, Placement& at, bool anyYaw);
  // --- the shell ---------------------------------------------------------------------------
  // A box or L room of 3-8 m, or (`classroom`) a box room of 6-10 by 6-9 m, up to 3.6 m high.
  void buildShell(bool classroom);
  void addCeilingLights();
  void addDoor();
  void addWindow();
  // Glass (the emitter, radiance drawn in [radianceLow, radianceHigh]), frame, sill, mullions.
  void addWindowAt(const Placement& at, double width, double height, double sill,
                   double radianceLow, double radianceHigh);
  // --- classroom pieces --------------------------------------------------------------------
  void paintClassroomShell();
  // Warm mid-tone wood, as school desks and chairs are (lrg360's: linear about 0.25 / 0.17 / 0.08).
  Material classroomWood();
  // Wooden or painted panelling on every wall up to `height`, in front of the skirting.
  void addDado(double height);
  void addBoard(int wallIndex);
  // 2-4 tall windows spread along one wall, brighter than a living room's.
  void addClassroomWindows(int wallIndex, double sill);
  // Rows of desks with chairs behind them, facing the board; places that are not free (the
  // rig's clearance, the door's swing) are left empty.
  void addDeskRows(int boardWallIndex);
  // A desk (top and book shelf on a metal frame) and its chair behind it (local z < 0).
  void addSchoolDesk(const Placement& at, double w, double d, double h, const Material& wood,
                     const Material& metal);
  // 2-6 glowing globes on cords in a grid under the ceiling, clear of the rig.
  void addPendantLamps();
  // --- living-room pieces -----------------------------------------------------------------
  void addRug();
  void addFurniture();
  void addBed();
  void addSofa();
  void addShelf();
  void addTable(bool freeStanding);
  void addCabinet();
  // A tall cabinet with 1-5 door panels, as in fitted bedrooms and kitchens: the large flat
  // lacquered fronts that lrg360's bedroom has and the other pieces here are too small to give.
  void addWardrobe();
  void addChair();
  void addSmallThing();
  void addPicture();
  void addFloorLamp();

  Scene& scene_;
  std::mt19937 rng_;
  int wardrobes_;
  std::vector<Wall> walls_;
  std::vector<Footprint> occupied_;
  std::pair<Vector2d, Vector2d> bounds_;
};

}  // namespace rig::synth::rooms
