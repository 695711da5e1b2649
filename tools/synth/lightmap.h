// Irradiance caching in light maps: deterministic, smooth diffuse shading for every surface.
#pragma once

// Why light maps: per-pixel Monte Carlo would give each camera its own noise, and the stereo
// ground truth needs the top and bottom images of one surface point to agree. Shading is
// computed once per surface texel (direct light with one fixed stratified pattern per light and
// shadow rays; indirect light by gathering over one fixed set of cosine-weighted directions),
// then every camera, probe and fisheye frame reads the same bilinear lookup.

#include <vector>

#include <Eigen/Core>

#include "tools/synth/scene.h"

namespace rig::synth {

struct LightMapSettings {
  double roomTexel = 0.04;     // metres per direct-light texel on walls, floor, ceiling
  double objectTexel = 0.025;  // metres per direct-light texel on furniture
  // Indirect light varies slowly, so it is gathered on a grid this many times coarser.
  int indirectCoarsening = 4;
  int lightSamplesPerAxis = 6;  // stratified samples per light: n x n
  int gatherDirections = 192;   // cosine-weighted directions per texel per bounce
  int bounces = 2;              // indirect bounces after direct light
  int threads = 2;
};

class LightMap {
 public:
  // Computes direct and indirect shading for every non-emitting primitive of the scene.
  LightMap(const Scene& scene, const LightMapSettings& settings);

  // Shading S = E / pi (linear RGB) at a hit: a bilinear lookup of the texel grid.
  Eigen::Vector3f shading(const Hit& hit) const;
  Eigen::Vector3f directShading(const Hit& hit) const;
  int directTexels() const { return static_cast<int>(fine_.point.size()); }
  int indirectTexels() const { return static_cast<int>(coarse_.point.size()); }
  // Shading the sun gives a surface facing it (S = E / pi); zero without Scene::sun.
  Eigen::Vector3f sunShading() const { return sunShading_; }

 private:
  struct Patch {
    int nu = 0, nv = 0, offset = 0;
    bool wraps = false;
  };
  // Texel grids over every patch of every non-emitting primitive.
  struct Layout {
    std::vector<int> firstPatch;  // per primitive
    std::vector<Patch> patches;
    std::vector<Eigen::Vector3d> point, normal;  // texel centres
    std::vector<int> primitive, patch;
    std::vector<Eigen::Vector2d> st;
    Eigen::Vector3f lookup(const std::vector<Eigen::Vector3f>& layer, const Hit& hit) const;
  };
  Layout layOut(double roomTexel, double objectTexel) const;
  // Adds Scene::sun to the direct light of every texel it reaches (before the bounces, so its
  // patches also light the room indirectly).
  void addSun(int threads);
  Eigen::Vector3f directAt(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                           int samplesPerAxis) const;

  const Scene& scene_;
  Layout fine_, coarse_;
  std::vector<Eigen::Vector3f> albedo_, direct_;  // on fine_
  std::vector<Eigen::Vector3f> indirect_;         // on coarse_, all bounces
  Eigen::Vector3f sunShading_ = Eigen::Vector3f::Zero();
};

// Albedo of a hit from its material (emitters: 1, see renderer.h), band-limited to a sample
// footprint of `footprint` metres.
Eigen::Vector3d surfaceAlbedo(const Scene& scene, const Hit& hit, double footprint);

}  // namespace rig::synth
