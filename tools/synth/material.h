// Procedural diffuse materials of `rig synth`: albedo evaluated analytically at a surface point.
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include <Eigen/Core>

namespace rig::synth {

enum class Pattern {
  Paint,      // subtle value-noise variation of one colour
  Wood,       // rings around the local x axis, grain noise
  Planks,     // floor boards: per-board tint, grain along the board, dark joints
  Tiles,      // square tiles with grout, per-tile tint
  Fabric,     // two-thread weave with slub noise
  Stripes,    // wallpaper stripes
  Checkers,   // two-colour checkers
  Wallpaper,  // repeating diamond-and-dot motif
  Marble,     // veined turbulence
  Carpet,     // speckled fibres
  Board,      // calibration checkerboard (see CalibrationBoard in synth.h)
};

const char* patternName(Pattern pattern);

struct Material {
  std::string name;
  Pattern pattern = Pattern::Paint;
  Eigen::Vector3d base{0.7, 0.7, 0.7};    // main colour, linear albedo
  Eigen::Vector3d accent{0.5, 0.5, 0.5};  // second colour (grout, stripes, veins, rings)
  double scale = 0.2;                     // pattern period in metres
  uint32_t seed = 0;
  // Board only: inner-corner grid and square size; board coordinates are the local point.
  int boardColumns = 0, boardRows = 0;
  // Clear-coat reflection on top of the diffuse albedo (`rig synth --specular`): Fresnel
  // reflectance at normal incidence (0 = a purely diffuse material, the default), the share of
  // it that is a blurred mirror image (the rest a rough sheen), and that blur in radians.
  double specular = 0.0;
  double gloss = 0.0;
  double glossBlur = 0.1;
};

// Linear albedo in [0, 1]. `local` is the point in the primitive's local frame (solid patterns
// such as wood and marble), `face` the point on the face in metres (2D patterns such as tiles),
// `footprint` the width in metres of the surface area one sample stands for: detail finer than
// it is faded to its mean (band limiting), so the texture does not alias.
Eigen::Vector3d albedo(const Material& material, const Eigen::Vector3d& local,
                       const Eigen::Vector2d& face, double footprint);

// A material with its pattern seed drawn from rng; colours are capped at 0.9 albedo.
Material makeMaterial(const std::string& name, Pattern pattern, const Eigen::Vector3d& base,
                      const Eigen::Vector3d& accent, double scale, std::mt19937& rng);

// Material factories drawing colours from realistic palettes.
Material randomWallMaterial(std::mt19937& rng);
Material randomFloorMaterial(std::mt19937& rng);
Material randomCeilingMaterial(std::mt19937& rng);
Material randomWoodMaterial(std::mt19937& rng);
// Dark brown planks: walnut-like brown (luminance 0.071) x U(low, high), a grain accent of
// 0.4-0.7 of it, planks of 0.08-0.2 m (the dark style's and --dark-floor's floors).
Material darkPlanksMaterial(const std::string& name, double low, double high, std::mt19937& rng);
Material randomFabricMaterial(std::mt19937& rng);
Material randomPaintedMaterial(std::mt19937& rng);
Material randomDecorMaterial(std::mt19937& rng);  // any pattern, bright colours
Material plainMaterial(const std::string& name, const Eigen::Vector3d& colour);

// Portable uniform numbers from the engine (std distributions differ between libraries).
double uniform(std::mt19937& rng, double low = 0.0, double high = 1.0);
int uniformInt(std::mt19937& rng, int low, int high);  // inclusive

// Uniform points in a box. Draws inside one call's or constructor's arguments happen in an
// unspecified order (GCC 12: right to left on x86-64, left to right on aarch64), which gave a
// seed different rooms on the two; these draw in a fixed order, the last component first (what
// x86-64 builds always did, so every seed keeps its room there).
Eigen::Vector2d uniform2(std::mt19937& rng, const Eigen::Vector2d& low,
                         const Eigen::Vector2d& high);
Eigen::Vector3d uniform3(std::mt19937& rng, const Eigen::Vector3d& low,
                         const Eigen::Vector3d& high);

}  // namespace rig::synth
