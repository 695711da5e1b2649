// `rig synth`: renders a seeded procedural room seen by the top-bottom 360 rig, with ground truth.
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tools/cli/options.h"
#include "tools/rig/command.h"
#include "tools/synth/synth.h"

namespace {

using rig::cli::UsageError;

// --exposure bounds: the images are encoded in float, and an exposure far outside what the
// automatic one picks (about 1-40 for these rooms) overflows to infinity or rounds every pixel
// to black, a white or black image that would look like a valid render.
constexpr double kMinExposure = 1e-6;
constexpr double kMaxExposure = 1e6;
constexpr const char* kExposureRange = "1e-6 to 1e6";

constexpr const char* kSummary =
    "Renders a deterministic procedural room (box or L-shaped, furniture, doors, windows, ceiling\n"
    "panels, lamps; diffuse, shadows, two indirect bounces from light maps) as seen by the\n"
    "top-bottom 360 rig, and writes into DIR (via DIR.partial, renamed when complete):\n"
    "top.exr bottom.exr (linear radiance), top.png bottom.png (sRGB at the exposure), depth.exr\n"
    "(radial metres, channel Y), normal.exr / normal.png (top camera frame, facing the camera),\n"
    "reflectance.exr / .png, shading.exr (top = reflectance * shading; emitters have reflectance\n"
    "1 and shading = radiance), probe_<i>.exr, top_fisheye.png bottom_fisheye.png (--fisheye),\n"
    "scene.json. The same seed gives the same image files bit for bit.";

// --probe may be repeated; the option parser takes each option once, so join them here.
std::vector<char*> joinProbes(int argc, char** argv, std::string& joined) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string value;
    bool isProbe = false;
    if (arg == "--probe" && i + 1 < argc) {
      value = argv[++i];
      isProbe = true;
    } else if (arg.rfind("--probe=", 0) == 0) {
      value = arg.substr(8);
      isProbe = true;
    }
    if (isProbe) {
      joined += (joined.empty() ? "" : ";") + value;
    } else {
      rest.push_back(argv[i]);
    }
  }
  return rest;
}

std::vector<double> numbers(const std::string& text, const std::string& what, size_t count) {
  std::vector<double> values;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ',');) {
    values.push_back(rig::cli::parseNumber(part, what));
  }
  if (values.size() != count) {
    throw UsageError(what + ": '" + text + "' needs " + std::to_string(count) +
                     " comma-separated numbers");
  }
  return values;
}

std::vector<Eigen::Vector3d> parseProbes(const std::string& joined) {
  std::vector<Eigen::Vector3d> probes;
  std::stringstream stream(joined);
  for (std::string item; std::getline(stream, item, ';');) {
    if (item.empty()) continue;
    const auto v = numbers(item, "--probe", 3);
    probes.emplace_back(v[0], v[1], v[2]);
  }
  return probes;
}

long boundedInteger(const rig::cli::Options& options, const char* name, long low, long high) {
  const long value = options.integer(name);
  if (value < low || value > high) {
    throw UsageError(std::string("--") + name + ": " + std::to_string(value) + " is not in [" +
                     std::to_string(low) + ", " + std::to_string(high) + "]");
  }
  return value;
}

int runSynth(int argc, char** argv) {
  std::string probeText;
  std::vector<char*> args = joinProbes(argc, argv, probeText);
  const int defaultThreads =
      static_cast<int>(std::max(1u, std::min(2u, std::thread::hardware_concurrency())));
  rig::cli::Options options("synth", kSummary);
  options.required("out", "DIR", "output folder (written as DIR.partial, then renamed)")
      .value("seed", "N", "room seed, 0..4294967295", "1")
      .value("style", "classic|dark|noir|classroom",
             "classic bright rooms, or the same layout as a dark modern interior (grey "
             "concrete, dark wood, black furniture, uneven light), or noir: dark with 3-5 "
             "floor-to-ceiling wardrobes and four fifths of the furniture black, or a "
             "classroom: rows of wooden desks facing a board, tall windows along one wall",
             "classic")
      .flag("specular",
            "add clear-coat reflections (a sheen on everything, glossy floors and furniture); "
            "top.exr then exceeds reflectance x shading")
      .flag("dark-floor",
            "a dark varnished wood floor (linear albedo 0.01-0.05), strongly glossy with "
            "--specular")
      .flag("sun",
            "sunlight through the windows: sharp bright patches in the ground-truth shading "
            "(rooms without a window get none; scene.json says)")
      .flag("sun-tall-window",
            "with --sun: the sun's window reaches from the floor nearly to the ceiling (a glazed "
            "door), so its patch is large and climbs the opposite wall")
      .value("size", "HxW", "equirect size of every image, W = 2H", "512x1024")
      .value("baseline", "M", "bottom camera at (0, M, 0) metres below the top one", "0.2")
      .value("exposure", "E",
             "multiply radiance by E (1e-6 to 1e6) before sRGB encoding (default: auto, the "
             "90th percentile luminance of top.exr maps to sRGB 0.8)")
      .value("probe", "X,Y,Z",
             "illumination map at this point of the top camera frame; "
             "repeat, or join points with ';'")
      .value("probe-size", "HxW", "size of the probe maps (default: --size)")
      .value("checkerboard", "WxH", "place a checkerboard with WxH inner corners")
      .value("square", "M", "checkerboard square size in metres", "0.05")
      .value("board-pose", "RX,RY,RZ,TX,TY,TZ",
             "board pose in the top camera frame: rotation vector (rad), translation (m)",
             "0,0,0,-0.2,-0.1,1.2")
      .flag("fisheye", "also write top_fisheye.png, bottom_fisheye.png (dual equidistant lenses)")
      .value("fov", "DEG", "fisheye field of view", "195")
      .value("fisheye-size", "S", "fisheye lens square S (frame 2S x S); default: image height")
      .value("lens-jitter", "PX", "max random offset of each lens centre, pixels", "2")
      .value("lens-misalignment", "DEG", "max random tilt of each lens", "0.5")
      .value("bottom-rotation", "RX,RY,RZ", "rig misalignment: bottom camera rotation vector (rad)",
             "0,0,0")
      .value("supersample", "N", "N x N samples per pixel for images", "3")
      .value("threads", "N", "worker threads", std::to_string(defaultThreads));
  if (!options.parse(static_cast<int>(args.size()), args.data())) return 0;

  rig::synth::SynthOptions synth;
  synth.seed = static_cast<uint32_t>(boundedInteger(options, "seed", 0, 4294967295L));
  try {
    synth.style = rig::synth::parseRoomStyle(options.text("style"));
  } catch (const std::exception& e) {
    throw UsageError(std::string("--style: ") + e.what());
  }
  synth.specular = options.flagSet("specular");
  synth.sun = options.flagSet("sun");
  synth.sunTallWindow = options.flagSet("sun-tall-window");
  if (synth.sunTallWindow && !synth.sun) throw UsageError("--sun-tall-window needs --sun");
  synth.darkFloor = options.flagSet("dark-floor");
  const cv::Size size = options.equirectSize("size");
  if (size.height < 8) throw UsageError("--size: height must be at least 8");
  synth.width = size.width;
  synth.height = size.height;
  synth.baseline = options.positive("baseline");
  if (options.has("exposure")) {
    const double exposure = options.positive("exposure");
    if (exposure < kMinExposure || exposure > kMaxExposure) {
      throw UsageError("--exposure: " + options.text("exposure") + " is outside " + kExposureRange +
                       " (the automatic exposure is about 1-40 for these rooms)");
    }
    synth.exposure = exposure;
  }
  synth.probes = parseProbes(probeText);
  if (!probeText.empty() && synth.probes.empty()) throw UsageError("--probe: no point given");
  if (options.has("probe-size")) synth.probeHeight = options.equirectSize("probe-size").height;
  if (options.has("checkerboard")) {
    const std::string text = options.text("checkerboard");
    const size_t x = text.find('x');
    if (x == std::string::npos) throw UsageError("--checkerboard: '" + text + "' is not WxH");
    rig::synth::CheckerboardSpec board;
    const double w = rig::cli::parseNumber(text.substr(0, x), "--checkerboard");
    const double h = rig::cli::parseNumber(text.substr(x + 1), "--checkerboard");
    if (w < 2 || h < 2 || w > 100 || h > 100 || w != std::floor(w) || h != std::floor(h)) {
      throw UsageError("--checkerboard: '" + text + "' needs whole inner-corner counts 2..100");
    }
    board.columns = static_cast<int>(w);
    board.rows = static_cast<int>(h);
    board.square = options.positive("square");
    const auto pose = numbers(options.text("board-pose"), "--board-pose", 6);
    board.rotation = {pose[0], pose[1], pose[2]};
    board.translation = {pose[3], pose[4], pose[5]};
    synth.board = board;
  }
  if (options.flagSet("fisheye")) {
    rig::synth::FisheyeSpec fisheye;
    fisheye.fovDegrees = options.positive("fov");
    if (fisheye.fovDegrees > 270) throw UsageError("--fov: at most 270 degrees");
    if (options.has("fisheye-size")) {
      fisheye.lensSize = static_cast<int>(boundedInteger(options, "fisheye-size", 16, 8192));
    }
    fisheye.centreJitter = options.number("lens-jitter");
    fisheye.misalignmentDegrees = options.number("lens-misalignment");
    if (fisheye.centreJitter < 0 || fisheye.misalignmentDegrees < 0) {
      throw UsageError("--lens-jitter and --lens-misalignment must not be negative");
    }
    synth.fisheye = fisheye;
  }
  synth.bottomRotation = options.vector3("bottom-rotation");
  synth.supersample = static_cast<int>(boundedInteger(options, "supersample", 1, 8));
  synth.threads = static_cast<int>(boundedInteger(options, "threads", 1, 64));

  rig::synth::checkOutputDirectory(options.text("out"));
  const rig::synth::SynthResult result = rig::synth::synthesize(synth);
  rig::synth::writeSynthOutput(result, synth, options.text("out"));
  std::cout << "rig synth: wrote " << options.text("out") << " (seed " << synth.seed << ", "
            << synth.width << "x" << synth.height << ", " << result.seconds.at("total") << " s)\n";
  return 0;
}

}  // namespace

RIG_COMMAND("synth", "render a deterministic synthetic room with ground truth", runSynth);
