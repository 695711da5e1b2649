// Procedural diffuse materials: pattern functions and colour palettes.
#include "tools/synth/material.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "pipeline/core/color.h"
#include "tools/synth/noise.h"

namespace rig::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;
using Rgb8 = std::array<int, 3>;

Eigen::Vector3d linear(const Rgb8& c) {
  return {srgbToLinear(c[0] / 255.f), srgbToLinear(c[1] / 255.f), srgbToLinear(c[2] / 255.f)};
}

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

double fract(double x) {
  return x - std::floor(x);
}

Eigen::Vector3d mixColour(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t) {
  return a + (b - a) * t;
}

// Distance (in units of the period) from x to the nearest multiple of the period.
double distanceToLine(double x) {
  return std::fabs(fract(x + 0.5) - 0.5);
}

uint32_t cell(double x) {
  return static_cast<uint32_t>(static_cast<int32_t>(std::floor(x)));
}

// An edge of nominal softness `width` drawn by a footprint `fp`: widened to the footprint, with
// its strength scaled down so that the line keeps its average darkness (no aliasing, no shift
// in mean colour as the image resolution changes).
struct SoftLine {
  double width, strength;
  SoftLine(double nominal, double fp)
      : width(std::max(nominal, fp)), strength(nominal / std::max(nominal, fp)) {}
  // 1 on the line, 0 away from it; `distance` from the line centre in metres.
  double at(double distance) const { return strength * (1.0 - smoothstep(0.0, width, distance)); }
};

Eigen::Vector3d paint(const Material& m, const Eigen::Vector3d& p, double fp) {
  const double n = fractalNoise(p * 6.0, m.seed, 3, fp * 6.0);
  return m.base * (0.94 + 0.12 * n);
}

Eigen::Vector3d wood(const Material& m, const Eigen::Vector3d& p, double fp) {
  // Rings around an axis parallel to x, off the piece so the rings show as curved bands.
  const Eigen::Vector3d q(p.x(), p.y() + 0.31, p.z() + 0.17);
  const double warp = fractalNoise({q.x() * 0.8, q.y() * 4.0, q.z() * 4.0}, m.seed, 3, fp * 4.0);
  const double rings = fract(std::hypot(q.y(), q.z()) / m.scale + 2.0 * warp);
  // Fine rings fade to their mean (0.25) once the footprint approaches the ring spacing.
  const double keep = detailWeight(m.scale, fp);
  const double band = 0.25 + keep * (smoothstep(0.55, 0.95, rings) - 0.25);
  const double grain =
      fractalNoise({q.x() * 3.0, q.y() * 90.0, q.z() * 90.0}, m.seed + 7, 2, fp * 90.0);
  return mixColour(m.base, m.accent, 0.75 * band) * (0.88 + 0.24 * grain);
}

Eigen::Vector3d planks(const Material& m, const Eigen::Vector2d& f, double fp) {
  const double width = m.scale, length = 6.0 * m.scale + 0.6;
  const double row = f.y() / width;
  const uint32_t rowId = cell(row);
  const double along = f.x() / length + hashUnit(rowId, m.seed);
  const uint32_t boardId = cell(along);
  const double tint = 0.8 + 0.4 * hashUnit(rowId, boardId, m.seed, 1);
  const double grainNoise =
      fractalNoise({f.x() * 1.5, f.y() * 25.0, rowId * 3.1 + boardId * 1.7}, m.seed, 3, fp * 25.0);
  const double streakKeep = detailWeight(2.0 * kPi / 180.0, fp);
  const double streaks = 0.5 + 0.5 * streakKeep * std::sin(f.y() * 180.0 + 10.0 * grainNoise);
  Eigen::Vector3d colour = mixColour(m.base, m.accent, 0.5 * streaks * grainNoise + 0.2);
  // Joints: ~3 mm dark lines between boards.
  const SoftLine line(0.003, fp);
  const double joint =
      std::max(line.at(distanceToLine(row) * width), line.at(distanceToLine(along) * length));
  return colour * tint * (1.0 - 0.55 * joint);
}

Eigen::Vector3d tiles(const Material& m, const Eigen::Vector2d& f, double fp) {
  const double size = m.scale;
  const double gu = distanceToLine(f.x() / size) * size, gv = distanceToLine(f.y() / size) * size;
  const SoftLine line(0.005, fp);
  const double grout = line.at(std::min(gu, gv));
  const double tint = 0.9 + 0.2 * hashUnit(cell(f.x() / size), cell(f.y() / size), m.seed);
  const double mottle = fractalNoise({f.x() * 12.0, f.y() * 12.0, 0.5}, m.seed, 3, fp * 12.0);
  const Eigen::Vector3d tile = m.base * tint * (0.93 + 0.14 * mottle);
  return mixColour(tile, m.accent, grout);
}

Eigen::Vector3d fabric(const Material& m, const Eigen::Vector3d& p, const Eigen::Vector2d& f,
                       double fp) {
  const double period = m.scale;
  const double keep = detailWeight(period, fp);
  const double warp = 0.5 + 0.5 * keep * std::sin(2.0 * kPi * f.x() / period);
  const double weft = 0.5 + 0.5 * keep * std::sin(2.0 * kPi * f.y() / period);
  const bool over = (cell(f.x() / period) + cell(f.y() / period)) % 2 == 0;
  const double weave = 0.5 + keep * ((over ? warp : weft) - 0.5);
  const double slub = fractalNoise(p * 15.0, m.seed, 3, fp * 15.0);
  const double heather = fractalNoise(p * 60.0, m.seed + 3, 2, fp * 60.0);
  const Eigen::Vector3d colour = mixColour(m.base, m.accent, 0.25 * heather);
  return colour * (0.8 + 0.15 * weave + 0.2 * (slub - 0.5));
}

Eigen::Vector3d stripes(const Material& m, const Eigen::Vector3d& p, const Eigen::Vector2d& f,
                        double fp) {
  const double x = fract(f.x() / m.scale) * m.scale;  // metres into the period
  const double edge = std::max(0.004, fp);
  const double band =
      smoothstep(0.0, edge, x) * (1.0 - smoothstep(0.38 * m.scale, 0.38 * m.scale + edge, x));
  const double thin = SoftLine(0.003, fp).at(std::fabs(x - 0.7 * m.scale));
  const Eigen::Vector3d colour =
      mixColour(mixColour(m.base, m.accent, band), m.accent * 0.7 + m.base * 0.3, thin);
  return colour * (0.95 + 0.1 * fractalNoise(p * 5.0, m.seed, 2, fp * 5.0));
}

// Soft 0/1 square wave of period 2 * size: 0 on even cells, 1 on odd, blended over the
// footprint at each edge.
double softParity(double x, double size, double fp) {
  const double cellCoordinate = x / size;
  const double toEdge = distanceToLine(cellCoordinate) * size;
  const double hard = cell(cellCoordinate) % 2 == 1 ? 1.0 : 0.0;
  const double blend = smoothstep(0.0, std::max(fp, 1e-4), toEdge);
  return 0.5 + (hard - 0.5) * blend;
}

Eigen::Vector3d checkers(const Material& m, const Eigen::Vector2d& f, double fp) {
  const double a = softParity(f.x(), m.scale, fp), b = softParity(f.y(), m.scale, fp);
  const double odd = a + b - 2.0 * a * b;  // soft xor
  return mixColour(m.base, m.accent, odd);
}

Eigen::Vector3d wallpaper(const Material& m, const Eigen::Vector3d& p, const Eigen::Vector2d& f,
                          double fp) {
  const double w = m.scale, h = 1.4 * m.scale;
  const double x = (fract(f.x() / w) - 0.5) * w, y = (fract(f.y() / h) - 0.5) * h;  // metres
  const double diamond = std::fabs(x) / w + std::fabs(y) / h * 0.9;
  const double ring = SoftLine(0.02 * w, fp).at(std::fabs(diamond - 0.32) * w);
  const double edge = std::max(0.02 * w, fp);
  const double dot = 1.0 - smoothstep(0.06 * w, 0.06 * w + edge, std::hypot(x, y));
  const double corner =
      1.0 - smoothstep(0.05 * w, 0.05 * w + edge,
                       std::hypot(0.5 * w - std::fabs(x), 0.5 * h - std::fabs(y)));
  const double motif = std::max({ring, dot, corner * 0.8});
  return mixColour(m.base, m.accent, motif) *
         (0.95 + 0.1 * fractalNoise(p * 4.0, m.seed, 2, fp * 4.0));
}

Eigen::Vector3d marble(const Material& m, const Eigen::Vector3d& p, double fp) {
  const double frequency = 2.0 / m.scale;
  const double turbulence = fractalNoise(p * frequency, m.seed, 5, fp * frequency);
  const double t = std::sin((p.x() + 0.6 * p.y() + 0.3 * p.z()) / m.scale * 3.0 + 8.0 * turbulence);
  const double veinKeep = detailWeight(0.3 * m.scale, fp);
  const double vein = 0.15 + veinKeep * (std::pow(1.0 - std::fabs(t), 6.0) - 0.15);
  const double cloud = fractalNoise(p * 3.0, m.seed + 5, 3, fp * 3.0);
  return mixColour(m.base * (0.92 + 0.1 * cloud), m.accent, 0.8 * vein);
}

Eigen::Vector3d carpet(const Material& m, const Eigen::Vector3d& p, double fp) {
  const double pile = fractalNoise(p * 40.0, m.seed, 3, fp * 40.0);
  const double fleckNoise = fractalNoise(p * 25.0, m.seed + 9, 2, fp * 25.0);
  const double fleck = smoothstep(0.62, 0.72, fleckNoise);
  return mixColour(m.base * (0.75 + 0.5 * pile), m.accent, 0.6 * fleck);
}

Eigen::Vector3d board(const Material& m, const Eigen::Vector3d& p, double fp) {
  // Board coordinates: inner corner (i, j) at (i * S, j * S); the primitive is centred on the
  // corner grid, so shift the local point back to that origin.
  const double s = m.scale;
  const double x = p.x() + 0.5 * (m.boardColumns - 1) * s;
  const double y = p.y() + 0.5 * (m.boardRows - 1) * s;
  const Eigen::Vector3d white = Eigen::Vector3d::Constant(0.8);
  const Eigen::Vector3d black = Eigen::Vector3d::Constant(0.03);
  if (x < -s || y < -s || x > m.boardColumns * s || y > m.boardRows * s) return white;
  // Square (i, j) = [(i-1) s, i s] x [(j-1) s, j s] is dark when i + j is even.
  const double a = softParity(x, s, fp), b = softParity(y, s, fp);
  const double light = a + b - 2.0 * a * b;
  return mixColour(black, white, light);
}

template <size_t N>
const Rgb8& pick(std::mt19937& rng, const std::array<Rgb8, N>& palette) {
  return palette[uniformInt(rng, 0, static_cast<int>(N) - 1)];
}

const std::array<Rgb8, 14> kWallPaints = {{{240, 236, 226},
                                           {245, 240, 230},
                                           {222, 205, 180},
                                           {200, 200, 198},
                                           {178, 190, 165},
                                           {180, 198, 214},
                                           {200, 130, 100},
                                           {225, 200, 140},
                                           {200, 190, 215},
                                           {190, 220, 200},
                                           {70, 105, 110},
                                           {110, 110, 118},
                                           {230, 215, 200},
                                           {160, 175, 190}}};
const std::array<std::array<Rgb8, 2>, 7> kWoods = {{{{{190, 150, 100}, {150, 105, 65}}},
                                                    {{{110, 75, 50}, {75, 48, 30}}},
                                                    {{{165, 95, 65}, {120, 60, 40}}},
                                                    {{{220, 190, 140}, {185, 145, 95}}},
                                                    {{{210, 195, 170}, {170, 150, 120}}},
                                                    {{{80, 58, 45}, {50, 34, 25}}},
                                                    {{{200, 160, 120}, {160, 110, 80}}}}};
const std::array<Rgb8, 12> kFabrics = {{{130, 130, 135},
                                        {40, 50, 90},
                                        {200, 150, 50},
                                        {120, 35, 50},
                                        {40, 120, 120},
                                        {230, 220, 200},
                                        {110, 115, 60},
                                        {170, 80, 45},
                                        {210, 160, 160},
                                        {60, 60, 65},
                                        {90, 130, 170},
                                        {180, 170, 150}}};
const std::array<std::array<Rgb8, 2>, 8> kTiles = {{{{{235, 235, 232}, {170, 168, 160}}},
                                                    {{{150, 150, 150}, {95, 95, 95}}},
                                                    {{{70, 110, 160}, {215, 215, 215}}},
                                                    {{{230, 215, 185}, {160, 150, 130}}},
                                                    {{{180, 95, 60}, {200, 190, 170}}},
                                                    {{{45, 45, 48}, {190, 190, 190}}},
                                                    {{{90, 140, 110}, {225, 225, 225}}},
                                                    {{{200, 190, 175}, {120, 115, 105}}}}};
const std::array<Rgb8, 10> kBright = {{{200, 60, 50},
                                       {230, 180, 40},
                                       {60, 120, 190},
                                       {70, 160, 90},
                                       {240, 240, 235},
                                       {30, 30, 35},
                                       {150, 80, 160},
                                       {230, 120, 60},
                                       {100, 190, 200},
                                       {210, 200, 180}}};

}  // namespace

Material makeMaterial(const std::string& name, Pattern pattern, const Eigen::Vector3d& base,
                      const Eigen::Vector3d& accent, double scale, std::mt19937& rng) {
  Material m;
  m.name = name;
  m.pattern = pattern;
  m.base = base.cwiseMin(0.9);
  m.accent = accent.cwiseMin(0.9);
  m.scale = scale;
  m.seed = static_cast<uint32_t>(rng());
  return m;
}

const char* patternName(Pattern pattern) {
  switch (pattern) {
    case Pattern::Paint:
      return "paint";
    case Pattern::Wood:
      return "wood";
    case Pattern::Planks:
      return "planks";
    case Pattern::Tiles:
      return "tiles";
    case Pattern::Fabric:
      return "fabric";
    case Pattern::Stripes:
      return "stripes";
    case Pattern::Checkers:
      return "checkers";
    case Pattern::Wallpaper:
      return "wallpaper";
    case Pattern::Marble:
      return "marble";
    case Pattern::Carpet:
      return "carpet";
    case Pattern::Board:
      return "checkerboard";
  }
  return "unknown";
}

Eigen::Vector3d albedo(const Material& m, const Eigen::Vector3d& local, const Eigen::Vector2d& face,
                       double fp) {
  Eigen::Vector3d a = m.base;
  switch (m.pattern) {
    case Pattern::Paint:
      a = paint(m, local, fp);
      break;
    case Pattern::Wood:
      a = wood(m, local, fp);
      break;
    case Pattern::Planks:
      a = planks(m, face, fp);
      break;
    case Pattern::Tiles:
      a = tiles(m, face, fp);
      break;
    case Pattern::Fabric:
      a = fabric(m, local, face, fp);
      break;
    case Pattern::Stripes:
      a = stripes(m, local, face, fp);
      break;
    case Pattern::Checkers:
      a = checkers(m, face, fp);
      break;
    case Pattern::Wallpaper:
      a = wallpaper(m, local, face, fp);
      break;
    case Pattern::Marble:
      a = marble(m, local, fp);
      break;
    case Pattern::Carpet:
      a = carpet(m, local, fp);
      break;
    case Pattern::Board:
      a = board(m, local, fp);
      break;
  }
  return a.cwiseMax(0.0).cwiseMin(0.95);
}

double uniform(std::mt19937& rng, double low, double high) {
  const double unit = static_cast<double>(rng()) * (1.0 / 4294967296.0);
  return low + (high - low) * unit;
}

int uniformInt(std::mt19937& rng, int low, int high) {
  const auto span = static_cast<uint32_t>(high - low + 1);
  return low + static_cast<int>(rng() % span);
}

Eigen::Vector2d uniform2(std::mt19937& rng, const Eigen::Vector2d& low,
                         const Eigen::Vector2d& high) {
  const double y = uniform(rng, low.y(), high.y());
  const double x = uniform(rng, low.x(), high.x());
  return {x, y};
}

Eigen::Vector3d uniform3(std::mt19937& rng, const Eigen::Vector3d& low,
                         const Eigen::Vector3d& high) {
  const double z = uniform(rng, low.z(), high.z());
  const double y = uniform(rng, low.y(), high.y());
  const double x = uniform(rng, low.x(), high.x());
  return {x, y, z};
}

Material randomWallMaterial(std::mt19937& rng) {
  const Eigen::Vector3d paintColour = linear(pick(rng, kWallPaints));
  const double choice = uniform(rng);
  if (choice < 0.45)
    return makeMaterial("wall paint", Pattern::Paint, paintColour, paintColour, 1, rng);
  const Eigen::Vector3d other = linear(pick(rng, kWallPaints));
  if (choice < 0.65) {
    return makeMaterial("wall stripes", Pattern::Stripes, paintColour, other,
                        uniform(rng, 0.12, 0.35), rng);
  }
  if (choice < 0.85) {
    return makeMaterial("wallpaper", Pattern::Wallpaper, paintColour, other,
                        uniform(rng, 0.12, 0.3), rng);
  }
  const auto& tile = kTiles[uniformInt(rng, 0, static_cast<int>(kTiles.size()) - 1)];
  return makeMaterial("wall tiles", Pattern::Tiles, linear(tile[0]), linear(tile[1]),
                      uniform(rng, 0.1, 0.3), rng);
}

Material randomFloorMaterial(std::mt19937& rng) {
  const double choice = uniform(rng);
  if (choice < 0.4) {
    const auto& w = kWoods[uniformInt(rng, 0, static_cast<int>(kWoods.size()) - 1)];
    return makeMaterial("floor planks", Pattern::Planks, linear(w[0]), linear(w[1]),
                        uniform(rng, 0.1, 0.22), rng);
  }
  if (choice < 0.7) {
    const auto& tile = kTiles[uniformInt(rng, 0, static_cast<int>(kTiles.size()) - 1)];
    return makeMaterial("floor tiles", Pattern::Tiles, linear(tile[0]), linear(tile[1]),
                        uniform(rng, 0.25, 0.6), rng);
  }
  if (choice < 0.85) {
    // One draw per statement (argument order is unspecified; see uniform2).
    const Eigen::Vector3d second = linear(pick(rng, kFabrics));
    const Eigen::Vector3d first = linear(pick(rng, kFabrics));
    return makeMaterial("carpet", Pattern::Carpet, first, second, 1, rng);
  }
  const Eigen::Vector3d a = linear(pick(rng, kWallPaints));
  return makeMaterial("marble floor", Pattern::Marble, a, a * 0.5, uniform(rng, 0.3, 0.8), rng);
}

Material randomCeilingMaterial(std::mt19937& rng) {
  if (uniform(rng) < 0.15) {
    const auto& w = kWoods[uniformInt(rng, 0, static_cast<int>(kWoods.size()) - 1)];
    return makeMaterial("ceiling boards", Pattern::Planks, linear(w[0]), linear(w[1]),
                        uniform(rng, 0.1, 0.2), rng);
  }
  const double grey = uniform(rng, 0.7, 0.85);
  return makeMaterial("ceiling paint", Pattern::Paint, Eigen::Vector3d(grey, grey, grey * 0.97),
                      Eigen::Vector3d::Constant(grey), 1, rng);
}

Material randomWoodMaterial(std::mt19937& rng) {
  const auto& w = kWoods[uniformInt(rng, 0, static_cast<int>(kWoods.size()) - 1)];
  return makeMaterial("wood", Pattern::Wood, linear(w[0]), linear(w[1]), uniform(rng, 0.008, 0.025),
                      rng);
}

Material darkPlanksMaterial(const std::string& name, double low, double high, std::mt19937& rng) {
  const Eigen::Vector3d brown = Eigen::Vector3d(0.11, 0.065, 0.035) * uniform(rng, low, high);
  // Drawn in the order x86-64 builds evaluated them as arguments (last first).
  const double scale = uniform(rng, 0.08, 0.2);
  const double accent = uniform(rng, 0.4, 0.7);
  return makeMaterial(name, Pattern::Planks, brown, brown * accent, scale, rng);
}

Material randomFabricMaterial(std::mt19937& rng) {
  const Eigen::Vector3d base = linear(pick(rng, kFabrics));
  if (uniform(rng) < 0.2) {
    const double scale = uniform(rng, 0.05, 0.15);  // drawn before the colour, as on x86-64
    return makeMaterial("fabric checks", Pattern::Checkers, base, linear(pick(rng, kFabrics)),
                        scale, rng);
  }
  const double scale = uniform(rng, 0.008, 0.016);
  return makeMaterial("fabric", Pattern::Fabric, base, linear(pick(rng, kFabrics)), scale, rng);
}

Material randomPaintedMaterial(std::mt19937& rng) {
  const double choice = uniform(rng);
  const Eigen::Vector3d base = linear(pick(rng, choice < 0.5 ? kWallPaints : kWallPaints));
  if (choice < 0.25) {
    return makeMaterial("marble", Pattern::Marble, base, base * 0.4, uniform(rng, 0.1, 0.3), rng);
  }
  return makeMaterial("painted", Pattern::Paint, base, base, 1, rng);
}

Material randomDecorMaterial(std::mt19937& rng) {
  const Eigen::Vector3d a = linear(pick(rng, kBright)), b = linear(pick(rng, kBright));
  switch (uniformInt(rng, 0, 3)) {
    case 0:
      return makeMaterial("decor stripes", Pattern::Stripes, a, b, uniform(rng, 0.03, 0.1), rng);
    case 1:
      return makeMaterial("decor checkers", Pattern::Checkers, a, b, uniform(rng, 0.03, 0.08), rng);
    case 2:
      return makeMaterial("decor marble", Pattern::Marble, a, b, uniform(rng, 0.05, 0.2), rng);
    default:
      return makeMaterial("decor paint", Pattern::Paint, a, a, 1, rng);
  }
}

Material plainMaterial(const std::string& name, const Eigen::Vector3d& colour) {
  Material m;
  m.name = name;
  m.pattern = Pattern::Paint;
  m.base = colour;
  m.accent = colour;
  return m;
}

}  // namespace rig::synth
