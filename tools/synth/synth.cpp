// `rig synth` as a library: validation, the render stages, and the output directory.
#include "tools/synth/synth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/normal_codec.h"
#include "tools/synth/dark_floor.h"
#include "tools/synth/specular_finish.h"
#include "tools/synth/sunlight.h"

namespace rig::synth {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using json = nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string describe(const Vector3d& p) {
  std::ostringstream out;
  out << p.x() << "," << p.y() << "," << p.z();
  return out.str();
}

json toJson(const Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}
json toJson(const Eigen::Vector3f& v) {
  return json::array({v.x(), v.y(), v.z()});
}
json toJson(const Eigen::Vector2d& v) {
  return json::array({v.x(), v.y()});
}

// A point the cameras or probes may occupy: inside the room and outside every solid.
void requireFreePoint(const Scene& scene, const Vector3d& point, const std::string& what) {
  if (!scene.room.contains(point, 0.01)) {
    throw Error(what + " (" + describe(point) + ") is outside the room");
  }
  const int solid = scene.solidContaining(point, 0.005);
  if (solid >= 0) {
    const int object = scene.primitives[solid].object;
    throw Error(what + " (" + describe(point) + ") is inside an object (" +
                (object >= 0 ? scene.objects[object].type : std::string("primitive")) + ")");
  }
}

void addBoard(Scene& scene, const CheckerboardSpec& spec) {
  if (spec.columns < 2 || spec.rows < 2 || !(spec.square > 0.0)) {
    throw Error("checkerboard needs at least 2x2 inner corners and a positive square size");
  }
  const double s = spec.square, thickness = 0.005;
  const Eigen::Matrix3d r = rotationFromVector(spec.rotation);
  SceneObject object;
  object.type = "checkerboard";
  const Vector3d centreBoard(0.5 * (spec.columns - 1) * s, 0.5 * (spec.rows - 1) * s,
                             0.5 * thickness);
  object.position = r * centreBoard + spec.translation;
  object.size = Vector3d((spec.columns + 3) * s, (spec.rows + 3) * s, thickness);
  object.materials = {"checkerboard"};
  scene.objects.push_back(object);
  Material m;
  m.name = "checkerboard";
  m.pattern = Pattern::Board;
  m.scale = s;
  m.boardColumns = spec.columns;
  m.boardRows = spec.rows;
  Primitive board;
  board.shape = Shape::Box;
  board.centre = object.position;
  board.rotation = r;
  board.half = 0.5 * object.size;
  board.material = scene.addMaterial(m);
  scene.addPrimitive(board);
}

double seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

DualFisheye lensesFor(const FisheyeSpec& spec, int lensSize, std::mt19937& rng) {
  auto offset = [&] {
    const double angle = uniform(rng, 0, 2 * kPi), r = uniform(rng, 0, spec.centreJitter);
    return Eigen::Vector2d(r * std::cos(angle), r * std::sin(angle));
  };
  auto tilt = [&] {
    const Vector3d axis = uniform3(rng, Vector3d::Constant(-1), Vector3d::Constant(1));
    const double angle = uniform(rng, 0, spec.misalignmentDegrees) * kPi / 180.0;
    return Vector3d(axis.normalized() * angle);
  };
  const Eigen::Vector2d frontOffset = offset(), rearOffset = offset();
  const Vector3d frontTilt = tilt(), rearTilt = tilt();
  return makeDualFisheye(lensSize, spec.fovDegrees, frontOffset, rearOffset, frontTilt, rearTilt);
}

}  // namespace

LightMapSettings defaultLightMapSettings(int height, int threads) {
  LightMapSettings s;
  const double coarse = std::clamp(512.0 / height, 1.0, 8.0);
  s.roomTexel = 0.04 * coarse;
  s.objectTexel = 0.025 * coarse;
  s.indirectCoarsening = coarse > 2.0 ? 2 : 4;
  s.lightSamplesPerAxis = coarse > 2.0 ? 4 : 6;
  s.gatherDirections = coarse > 2.0 ? 96 : 192;
  s.bounces = 2;
  s.threads = threads;
  return s;
}

double autoExposure(const cv::Mat& radiance) {
  std::vector<float> luminance;
  luminance.reserve(radiance.total());
  for (int v = 0; v < radiance.rows; ++v) {
    const auto* row = radiance.ptr<cv::Vec3f>(v);
    for (int u = 0; u < radiance.cols; ++u) {
      luminance.push_back(0.2126f * row[u][0] + 0.7152f * row[u][1] + 0.0722f * row[u][2]);
    }
  }
  if (luminance.empty()) return 1.0;
  const size_t k = luminance.size() * 9 / 10;
  std::nth_element(luminance.begin(), luminance.begin() + k, luminance.end());
  const double p90 = luminance[k];
  return p90 > 0.0 ? srgbToLinear(0.8f) / p90 : 1.0;
}

SynthResult synthesize(const SynthOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!(options.baseline > 0.0)) throw Error("baseline must be positive");
  if (options.height < 4 || options.width != 2 * options.height) {
    throw Error("image size must be W = 2H with H >= 4");
  }
  SynthResult result;
  const bool noir = options.style == RoomStyle::Noir;
  if (options.style == RoomStyle::Classroom) {
    result.scene = generateClassroom(options.seed, options.baseline);
  } else {
    result.scene =
        generateRoom(options.seed, options.baseline, noir ? noirWardrobes(options.seed) : 0);
  }
  if (options.style == RoomStyle::Dark || noir) {
    applyDarkInteriorStyle(*result.scene, options.seed, noir ? kNoirBlackShare : kDarkBlackShare);
  }
  if (options.specular) applySpecularFinish(*result.scene, options.seed);
  if (options.darkFloor) applyDarkFloor(*result.scene, options.seed, options.specular);
  if (options.sun) addSunThroughWindow(*result.scene, options.seed, options.sunTallWindow);
  Scene& scene = *result.scene;
  if (options.board) {
    addBoard(scene, *options.board);
    scene.finalize();
  }
  const Vector3d bottomCentre(0, options.baseline, 0);
  requireFreePoint(scene, Vector3d::Zero(), "top camera");
  requireFreePoint(scene, bottomCentre,
                   "bottom camera (baseline " + std::to_string(options.baseline) + " m)");
  for (size_t i = 0; i < options.probes.size(); ++i) {
    requireFreePoint(scene, options.probes[i], "probe " + std::to_string(i));
  }
  result.seconds["scene"] = seconds(start);

  auto stage = std::chrono::steady_clock::now();
  result.lightMapSettings = options.lightMap
                                ? *options.lightMap
                                : defaultLightMapSettings(options.height, options.threads);
  result.lightMap = std::make_unique<LightMap>(scene, result.lightMapSettings);
  result.seconds["light_map"] = seconds(stage);

  const RenderSettings render{options.supersample, options.threads};
  const Equirect grid(options.width, options.height);
  stage = std::chrono::steady_clock::now();
  result.top = renderEquirect(scene, *result.lightMap, CameraView{}, grid, render, true);
  result.seconds["top"] = seconds(stage);
  stage = std::chrono::steady_clock::now();
  const CameraView bottomView{bottomCentre, rotationFromVector(options.bottomRotation)};
  result.bottom = renderEquirect(scene, *result.lightMap, bottomView, grid, render, false);
  result.seconds["bottom"] = seconds(stage);

  stage = std::chrono::steady_clock::now();
  const int probeHeight = options.probeHeight > 0 ? options.probeHeight : options.height;
  for (const Vector3d& probe : options.probes) {
    const CameraView view{probe, Eigen::Matrix3d::Identity()};
    result.probes.push_back(renderEquirect(scene, *result.lightMap, view,
                                           Equirect(2 * probeHeight, probeHeight), render, false)
                                .radiance);
  }
  result.seconds["probes"] = seconds(stage);

  result.exposure = options.exposure ? *options.exposure : autoExposure(result.top.radiance);

  if (options.fisheye) {
    stage = std::chrono::steady_clock::now();
    std::mt19937 rng(options.seed ^ 0x5eed1e57U);
    const int lensSize = options.fisheye->lensSize > 0 ? options.fisheye->lensSize : options.height;
    result.topLenses = lensesFor(*options.fisheye, lensSize, rng);
    result.bottomLenses = lensesFor(*options.fisheye, lensSize, rng);
    result.topFisheye =
        renderFisheye(scene, *result.lightMap, CameraView{}, result.topLenses, render);
    result.bottomFisheye =
        renderFisheye(scene, *result.lightMap, bottomView, result.bottomLenses, render);
    result.seconds["fisheye"] = seconds(stage);
  }
  result.seconds["total"] = seconds(start);
  return result;
}

namespace {

json lensJson(const FisheyeLens& lens, bool rear) {
  // The misalignment alone, relative to the nominal orientation (identity or R_y(180 deg)).
  const Eigen::Matrix3d nominal =
      rear ? rotationFromVector(Vector3d(0, kPi, 0)) : Eigen::Matrix3d::Identity();
  return {{"model", "equidistant r = focal * theta"},
          {"fov_degrees", lens.fovDegrees},
          {"focal_pixels", lens.focal},
          {"centre_pixels", toJson(lens.centre)},
          {"rotation_vector", toJson(rotationToVector(lens.rotation))},
          {"misalignment_rotation_vector",
           toJson(rotationToVector(nominal.transpose() * lens.rotation))}};
}

json sceneJson(const SynthResult& result, const SynthOptions& options) {
  const Scene& scene = *result.scene;
  json j;
  j["generator"] = "rig synth";
  j["seed"] = options.seed;
  j["style"] = roomStyleName(options.style);
  j["specular"] = options.specular;
  j["dark_floor"] = options.darkFloor;
  j["size"] = {{"width", options.width}, {"height", options.height}};
  j["baseline"] = options.baseline;
  j["exposure"] = result.exposure;
  j["exposure_mode"] = options.exposure ? "given" : "auto: 90th percentile luminance -> sRGB 0.8";
  j["frame"] = "top camera: x right, y down, z forward; bottom camera at (0, baseline, 0)";
  j["bottom_rotation_vector"] = toJson(options.bottomRotation);
  json outline = json::array();
  for (const auto& p : scene.room.outline) outline.push_back(toJson(p));
  j["room"] = {{"shape", scene.room.shape},
               {"width", scene.room.extent.x()},
               {"depth", scene.room.extent.y()},
               {"height", scene.room.floorY - scene.room.ceilingY},
               {"floor_y", scene.room.floorY},
               {"ceiling_y", scene.room.ceilingY},
               {"camera_height_above_floor", scene.room.floorY},
               {"outline_xz", outline}};
  json lights = json::array();
  for (const Light& light : scene.lights) {
    const Primitive& p = scene.primitives[light.primitive];
    json l = {{"type", light.type},
              {"shape", p.shape == Shape::Sphere ? "sphere" : "quad"},
              {"position", toJson(p.centre)},
              {"radiance", toJson(p.emission)}};
    if (p.shape == Shape::Sphere) {
      l["radius"] = p.half.x();
    } else {
      l["size"] = {2 * p.half.x(), 2 * p.half.y()};
      l["normal"] = toJson(Vector3d(p.rotation.col(2)));
    }
    lights.push_back(l);
  }
  j["lights"] = lights;
  if (scene.sun) {
    const Sun& sun = *scene.sun;
    j["sun"] = {{"direction", toJson(sun.direction)},
                {"through_window_light", sun.window},
                {"tall_window", options.sunTallWindow},
                {"strength_over_median_direct_shading", sun.strength},
                {"shading", toJson(result.lightMap->sunShading())}};
  } else {
    j["sun"] = nullptr;  // not asked for, or the room has no window
  }
  json objects = json::array();
  std::vector<int> primitiveCount(scene.objects.size(), 0);
  for (const Primitive& p : scene.primitives) {
    if (p.object >= 0) ++primitiveCount[p.object];
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    objects.push_back({{"type", o.type},
                       {"position", toJson(o.position)},
                       {"size", toJson(o.size)},
                       {"yaw_degrees", o.yawDegrees},
                       {"materials", o.materials},
                       {"primitives", primitiveCount[i]}});
  }
  j["objects"] = objects;
  json materials = json::array();
  for (const Material& m : scene.materials) {
    materials.push_back({{"name", m.name},
                         {"pattern", patternName(m.pattern)},
                         {"base", toJson(m.base)},
                         {"accent", toJson(m.accent)},
                         {"scale", m.scale}});
  }
  j["materials"] = materials;
  json probes = json::array();
  for (size_t i = 0; i < options.probes.size(); ++i) {
    probes.push_back({{"file", "probe_" + std::to_string(i) + ".exr"},
                      {"position", toJson(options.probes[i])},
                      {"height", result.probes[i].rows}});
  }
  j["probes"] = probes;
  if (options.board) {
    const auto& b = *options.board;
    j["checkerboard"] = {{"inner_corners", {b.columns, b.rows}},
                         {"square", b.square},
                         {"rotation_vector", toJson(b.rotation)},
                         {"translation", toJson(b.translation)},
                         {"board_frame",
                          "corner (i,j) at (i*square, j*square, 0); "
                          "X_cam = R * X_board + t"}};
  }
  if (options.fisheye) {
    json cams;
    for (const auto& [name, lenses] :
         {std::pair<const char*, const DualFisheye*>{"top", &result.topLenses},
          {"bottom", &result.bottomLenses}}) {
      cams[name] = {{"file", std::string(name) + "_fisheye.png"},
                    {"width", 2 * lenses->lensSize},
                    {"height", lenses->lensSize},
                    {"front", lensJson(lenses->front, false)},
                    {"rear", lensJson(lenses->rear, true)}};
    }
    cams["geometry"] = "tools/synth/fisheye.h";
    j["fisheye"] = cams;
  }
  const LightMapSettings& lm = result.lightMapSettings;
  j["render"] = {{"supersample", options.supersample},
                 {"light_map_texel_room_m", lm.roomTexel},
                 {"light_map_texel_objects_m", lm.objectTexel},
                 {"light_map_direct_texels", result.lightMap->directTexels()},
                 {"light_map_indirect_texels", result.lightMap->indirectTexels()},
                 {"indirect_coarsening", lm.indirectCoarsening},
                 {"light_samples_per_light", lm.lightSamplesPerAxis * lm.lightSamplesPerAxis},
                 {"gather_directions", lm.gatherDirections},
                 {"indirect_bounces", lm.bounces},
                 {"primitives", scene.primitives.size()},
                 {"threads", options.threads},
                 {"emitters", "reflectance 1, shading = emitted radiance"}};
  j["render_seconds"] = result.seconds;
  return j;
}

void writeLayout(const SynthResult& result, const SynthOptions& options, const fs::path& dir) {
  auto path = [&](const char* name) { return (dir / name).string(); };
  const float exposure = static_cast<float>(result.exposure);
  writeExr(path("top.exr"), result.top.radiance);
  writeExr(path("bottom.exr"), result.bottom.radiance);
  writePng(path("top.png"), linearToSrgb8(result.top.radiance, exposure));
  writePng(path("bottom.png"), linearToSrgb8(result.bottom.radiance, exposure));
  writeExr(path("depth.exr"), result.top.depth);
  writeExr(path("normal.exr"), result.top.normal);
  writePng(path("normal.png"), encodeNormalPng(result.top.normal));
  writeExr(path("reflectance.exr"), result.top.reflectance);
  writePng(path("reflectance.png"), linearToSrgb8(result.top.reflectance));
  writeExr(path("shading.exr"), result.top.shading);
  for (size_t i = 0; i < result.probes.size(); ++i) {
    writeExr((dir / ("probe_" + std::to_string(i) + ".exr")).string(), result.probes[i]);
  }
  if (!result.topFisheye.empty()) {
    writePng(path("top_fisheye.png"), linearToSrgb8(result.topFisheye, exposure));
    writePng(path("bottom_fisheye.png"), linearToSrgb8(result.bottomFisheye, exposure));
  }
  const std::string text = sceneJson(result, options).dump(2) + "\n";
  writeAtomically(path("scene.json"), [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << text;
    if (!out.flush()) throw Error("cannot write " + temp);
  });
}

}  // namespace

namespace {

struct OutputPaths {
  fs::path target, partial;
};

OutputPaths outputPaths(const std::string& directory) {
  fs::path target = fs::path(directory).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  if (target.empty()) throw Error("output folder name is empty");
  return {target, fs::path(target.string() + ".partial")};
}

void requireReplaceable(const fs::path& target) {
  std::error_code ec;
  if (!fs::exists(target, ec)) return;
  const bool replaceable = fs::is_directory(target, ec) &&
                           (fs::is_empty(target, ec) || fs::exists(target / "scene.json", ec));
  if (!replaceable) throw Error(target.string() + " exists and is not a previous rig synth output");
}

void createPartial(const fs::path& partial) {
  std::error_code ec;
  fs::remove_all(partial, ec);
  ec.clear();
  if (!fs::create_directories(partial, ec) || ec) {
    throw Error("cannot create " + partial.string() + ": " +
                (ec ? ec.message() : std::string("it already exists")));
  }
}

}  // namespace

void checkOutputDirectory(const std::string& directory) {
  const OutputPaths paths = outputPaths(directory);
  requireReplaceable(paths.target);
  createPartial(paths.partial);
  std::error_code ec;
  fs::remove_all(paths.partial, ec);
}

void writeSynthOutput(const SynthResult& result, const SynthOptions& options,
                      const std::string& directory) {
  const OutputPaths paths = outputPaths(directory);
  requireReplaceable(paths.target);
  writeFolderAtomically(
      paths.target.string(),
      [&](const std::string& partial) { writeLayout(result, options, partial); },
      ExistingFolder::kReplace);
}

}  // namespace rig::synth
