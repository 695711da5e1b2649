// `rig process`: the whole pipeline on a top/bottom pair, results folder with manifest and preview.
#include <ctime>
#include <iostream>
#include <optional>
#include <sstream>

#include "calibration/rig_file.h"
#include "calibration/rig_stitching.h"
#include "pipeline/core/checksum.h"
#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/normal_codec.h"
#include "pipeline/core/short_number.h"
#include "pipeline/process/process.h"
#include "pipeline/process/process_parameters.h"
#include "pipeline/process/result_writer.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/shipped_model.h"
#include "tools/cli/options.h"
#include "tools/rig/command.h"

namespace {

// Help-text defaults are written as on a command line ("1.5", not "1.500000").
using rig::shortNumber;

std::vector<Eigen::Vector3d> parseProbes(const std::string& text) {
  std::vector<Eigen::Vector3d> points;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ';');) {
    std::vector<std::string> parts;
    std::stringstream coords(item);
    for (std::string part; std::getline(coords, part, ',');) parts.push_back(part);
    if (parts.size() != 3) throw rig::cli::UsageError("--probes: '" + item + "' is not x,y,z");
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = rig::cli::parseNumber(parts[k], "--probes");
    points.push_back(p);
  }
  if (points.empty()) throw rig::cli::UsageError("--probes: no point given");
  return points;
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

cv::Mat readRgb8(const std::string& path) {
  cv::Mat image = rig::readPng(path);
  rig::requireEquirect(image, path.c_str());
  return image;
}

// An on|off option as a bool; another word is a one-line usage error naming it.
bool onOff(const rig::cli::Options& options, const std::string& name) {
  const std::string value = options.text(name);
  if (value != "on" && value != "off") {
    throw rig::cli::UsageError("--" + name + ": '" + value + "' is neither on nor off");
  }
  return value == "on";
}

int runProcess(int argc, char** argv) {
  // The help's defaults are the pipeline's own, so the two cannot drift apart.
  const rig::refine::RefineOptions refineDefaults = rig::process::pipelineRefineOptions();
  const rig::normals::ManhattanOptions manhattanDefaults;
  rig::cli::Options options(
      "process",
      "Runs the whole pipeline on a rectified top/bottom equirect pair: stereo depth, the "
      "near-field light, RN-Net reflectance and normals, shading, refinement, illumination maps "
      "and mirror/diffuse sphere inserts at probe points. Writes into DIR (assembled in "
      "DIR.partial, renamed when complete): depth.exr/png, confidence.exr, points.ply, "
      "normal.exr/png, reflectance.exr/png (coarse), reflectance_refined.exr/png, "
      "shading_initial.exr, shading.exr/png (refined), floor_reflection.exr (when taken out), "
      "gloss_factor.exr (when the gloss correction runs: its factor on the refined reflectance), "
      "plane_flattening.exr (when the plane flattening runs: the factor it divided out), "
      "light_<i>.exr/png, insert_<i>.png, "
      "preview.png (contact sheet of everything) and manifest.json (inputs and checksums, "
      "parameters, software version, seconds per stage, quality indicators).");
  options.required("top", "PNG", "top camera equirect, 8-bit sRGB (the reference camera)")
      .required("bottom", "PNG", "bottom camera equirect, same size, rectified")
      .value("baseline", "METRES", "distance between the camera centres (with --calib: rig.yaml's)")
      .value("calib", "FILE",
             "rig.yaml: --top and --bottom are then dual-fisheye frames, stitched and rectified")
      .value("hdr", "EXR", "linear HDR version of the top image, used for the lighting")
      .value("model", "FILE|none",
             "RN-Net model; default the shipped int8 model; 'none' = normals from depth")
      .value("matcher", "sgm|sgbm", "stereo matcher", "sgm")
      .value("probes", "X,Y,Z[;X,Y,Z...]",
             "illumination-map points in metres, top camera frame (default: 4 around the camera)")
      .value("map-size", "HxW", "illumination map size (default: the input size)")
      .value("radius", "METRES", "radius of the inserted spheres (default: 8% of their distance)")
      .value("threads", "N", "worker threads", "2")
      .value("manhattan", "on|off",
             "snap normals onto the room's floor/ceiling and wall axes where the image agrees",
             "on")
      .value("net-base", "depth|manhattan-depth|manhattan-net",
             "RN-Net's normal base: from depth, snapped depth normals, a snapped first pass",
             "depth")
      .value("net-height", "H",
             "run RN-Net at H x 2H (its training size; a multiple of 128) and enlarge its outputs; "
             "0 = input size",
             std::to_string(rig::process::ProcessOptions().netHeight))
      .value("net-mirror", "on|off",
             "also run RN-Net on the mirror image and average the two (one more net run)", "on")
      .value("gloss-correction", "auto|on|off",
             "darken the refined reflectance where the two cameras disagree as glossy surfaces "
             "do (gloss_factor.exr); auto = on, except on the sgbm matcher's depth, where it was "
             "measured to make the reflectance worse",
             rig::process::glossModeName(rig::process::ProcessOptions().glossCorrection))
      .value("plane-flattening", "on|off",
             "divide the slow variation of the refined reflectance on each floor, ceiling and "
             "wall plane out of it as missed shading (plane_flattening.exr); material edges "
             "and texture stay",
             rig::process::ProcessOptions().planeFlattening ? "on" : "off")
      .value("flatten-sigma", "PX", "the plane flattening's blur, pixels at 512 rows",
             shortNumber(rig::process::ProcessOptions().flattening.sigmaPixels))
      .value("flatten-edge", "E",
             "the plane flattening's material edge: a log-reflectance step above E",
             shortNumber(rig::process::ProcessOptions().flattening.edgeLog))
      .value("net-detail", "A",
             "put the full-size image's detail back into the net's enlarged reflectance, "
             "(image / image at the net's size)^A; 0 = plain enlargement",
             shortNumber(rig::process::ProcessOptions().netDetail))
      .value("floor-reflection", "K",
             "take the glossy floor's mirror image of the room out of the image before "
             "reflectance (K x the fitted gain; 0 = off)",
             shortNumber(rig::process::ProcessOptions().floorReflection.strength))
      .value("floor-reflection-blur", "PX", "blur of the floor's mirror image, pixels at 512 rows",
             shortNumber(rig::process::ProcessOptions().floorReflection.blurPixels))
      .value("floor-reflection-for", "all|refine",
             "who sees the image without the floor's reflection: RN-Net and the refinement, or "
             "only the refinement (and the image / shading start)",
             "all")
      .value("floor-reflection-margin", "PX",
             "the floor reflection's fit skips pixels this close to the floor's edge (at 512 rows)",
             shortNumber(rig::process::ProcessOptions().floorReflection.edgeMarginPixels))
      .value("occlusion-sheet", "N",
             "the shading's light closes the depth's steps with N lights per step (0..16), in "
             "the darker side's colour (0 = off: what lies behind an edge shows through)",
             std::to_string(rig::process::ProcessOptions().shading.light.sheetLightsPerEdge))
      .value("depth", "EXR", "known depth (e.g. ground truth) instead of stereo, for experiments")
      .value("normals", "EXR|PNG",
             "known normals (EXR xyz or the lrg360 PNG code) instead of estimated, for experiments")
      .value("coarse", "net|shading|blend",
             "refinement start: RN-Net reflectance, image / shading, or their geometric mean",
             "net")
      .value("refine-pull", "MU", "refinement pull towards the starting R and S",
             shortNumber(refineDefaults.pull))
      .value("refine-lambda1", "L", "refinement TV weight on the reflectance",
             shortNumber(refineDefaults.lambdaReflectance))
      .value("refine-lambda2", "L", "refinement smoothness weight on the shading",
             shortNumber(refineDefaults.lambdaShading))
      .value("refine-unexplained", "K",
             "leave out of the refinement's data term pixels brighter than K x the start's "
             "R.S (reflections, sun patches); 0 = off",
             shortNumber(refineDefaults.unexplainedClip))
      .value("refine-unexplained-on", "all|floors",
             "where --refine-unexplained applies: every pixel or only floors",
             rig::process::ProcessOptions().unexplainedWhere ==
                     rig::process::ProcessOptions::UnexplainedWhere::Floors
                 ? "floors"
                 : "all")
      .value("manhattan-window", "PX", "Manhattan voting window at 512 rows (odd)",
             shortNumber(manhattanDefaults.window))
      .value("manhattan-threshold", "DEG", "a normal votes for an axis within this angle",
             shortNumber(manhattanDefaults.thresholdDegrees))
      .value("manhattan-eps", "E", "guided-filter regulariser (smaller follows edges)",
             shortNumber(manhattanDefaults.eps))
      .flag("overwrite", "replace DIR if it holds an earlier result (a manifest.json) or is empty")
      .flag("quiet", "no progress on stderr")
      .required("out", "DIR", "results folder");
  if (!options.parse(argc, argv)) return 0;

  rig::process::ProcessOptions settings;
  const std::string matcher = options.text("matcher");
  if (matcher == "sgm") {
    settings.depth.matcher = rig::depth::Matcher::Sgm;
  } else if (matcher == "sgbm") {
    settings.depth.matcher = rig::depth::Matcher::Sgbm;
  } else {
    throw rig::cli::UsageError("--matcher: '" + matcher + "' is neither sgm nor sgbm");
  }
  const long threads = options.integer("threads");
  if (threads < 1 || threads > 64) throw rig::cli::UsageError("--threads must be 1..64");
  settings.threads = static_cast<int>(threads);
  if (options.has("radius")) settings.sphereRadius = options.positive("radius");
  if (options.has("probes")) settings.probes = parseProbes(options.text("probes"));
  if (options.has("map-size")) settings.mapHeight = options.equirectSize("map-size").height;
  settings.manhattanNormals = onOff(options, "manhattan");
  const std::string coarse = options.text("coarse");
  using Coarse = rig::process::ProcessOptions::CoarseReflectance;
  if (coarse == "net") {
    settings.coarse = Coarse::Net;
  } else if (coarse == "shading") {
    settings.coarse = Coarse::Shading;
  } else if (coarse == "blend") {
    settings.coarse = Coarse::Blend;
  } else {
    throw rig::cli::UsageError("--coarse: '" + coarse + "' is not net, shading or blend");
  }
  settings.refine.pull = static_cast<float>(options.positive("refine-pull"));
  settings.refine.lambdaReflectance = static_cast<float>(options.positive("refine-lambda1"));
  settings.refine.lambdaShading = static_cast<float>(options.positive("refine-lambda2"));
  const double clip = options.number("refine-unexplained");
  if (!(clip == 0 || clip >= 1))
    throw rig::cli::UsageError("--refine-unexplained must be 0 (off) or >= 1");
  settings.refine.unexplainedClip = static_cast<float>(clip);
  const std::string unexplainedOn = options.text("refine-unexplained-on");
  using UnexplainedWhere = rig::process::ProcessOptions::UnexplainedWhere;
  if (unexplainedOn == "floors") {
    settings.unexplainedWhere = UnexplainedWhere::Floors;
  } else if (unexplainedOn == "all") {
    settings.unexplainedWhere = UnexplainedWhere::Everywhere;
  } else {
    throw rig::cli::UsageError("--refine-unexplained-on: '" + unexplainedOn +
                               "' is not all or floors");
  }
  const std::string netBase = options.text("net-base");
  using NetBase = rig::process::ProcessOptions::NetBase;
  if (netBase == "depth") {
    settings.netBase = NetBase::Depth;
  } else if (netBase == "manhattan-depth") {
    settings.netBase = NetBase::ManhattanDepth;
  } else if (netBase == "manhattan-net") {
    settings.netBase = NetBase::ManhattanNet;
  } else {
    throw rig::cli::UsageError("--net-base: '" + netBase +
                               "' is not depth, manhattan-depth or manhattan-net");
  }
  settings.netMirror = onOff(options, "net-mirror");
  const std::string gloss = options.text("gloss-correction");
  using GlossMode = rig::process::ProcessOptions::GlossMode;
  if (gloss == "auto") {
    settings.glossCorrection = GlossMode::Auto;
  } else if (gloss == "on") {
    settings.glossCorrection = GlossMode::On;
  } else if (gloss == "off") {
    settings.glossCorrection = GlossMode::Off;
  } else {
    throw rig::cli::UsageError("--gloss-correction: '" + gloss + "' is not auto, on or off");
  }
  settings.planeFlattening = onOff(options, "plane-flattening");
  const double flattenSigma = options.number("flatten-sigma");
  if (!(flattenSigma >= 1.0 && flattenSigma <= 200.0)) {
    throw rig::cli::UsageError("--flatten-sigma: '" + options.text("flatten-sigma") +
                               "' is not 1..200 pixels");
  }
  settings.flattening.sigmaPixels = flattenSigma;
  const double flattenEdge = options.number("flatten-edge");
  if (!(flattenEdge > 0.0 && flattenEdge <= 5.0)) {
    throw rig::cli::UsageError("--flatten-edge: '" + options.text("flatten-edge") +
                               "' is not above 0 and at most 5");
  }
  settings.flattening.edgeLog = flattenEdge;
  const double netDetail = options.number("net-detail");
  if (!(netDetail >= 0.0 && netDetail <= 2.0))
    throw rig::cli::UsageError("--net-detail must be 0..2");
  settings.netDetail = netDetail;
  const double floorReflection = options.number("floor-reflection");
  if (!(floorReflection >= 0.0 && floorReflection <= 4.0))
    throw rig::cli::UsageError("--floor-reflection must be 0..4");
  settings.floorReflection.strength = static_cast<float>(floorReflection);
  const double floorBlur = options.number("floor-reflection-blur");
  if (!(floorBlur >= 0.0 && floorBlur <= 64.0))
    throw rig::cli::UsageError("--floor-reflection-blur must be 0..64 pixels");
  settings.floorReflection.blurPixels = static_cast<float>(floorBlur);
  const std::string floorFor = options.text("floor-reflection-for");
  if (floorFor != "all" && floorFor != "refine") {
    throw rig::cli::UsageError("--floor-reflection-for: '" + floorFor +
                               "' is neither all nor refine");
  }
  settings.floorReflectionForNet = floorFor == "all";
  const double floorMargin = options.number("floor-reflection-margin");
  if (!(floorMargin >= 0.0 && floorMargin <= 64.0))
    throw rig::cli::UsageError("--floor-reflection-margin must be 0..64 pixels");
  settings.floorReflection.edgeMarginPixels = static_cast<float>(floorMargin);
  const long sheet = options.integer("occlusion-sheet");
  if (sheet < 0 || sheet > 16) throw rig::cli::UsageError("--occlusion-sheet must be 0..16");
  settings.shading.light.sheetLightsPerEdge = static_cast<int>(sheet);
  settings.netHeight = static_cast<int>(options.integer("net-height"));
  if (settings.netHeight < 0 || settings.netHeight > 8192) {
    throw rig::cli::UsageError("--net-height must be 0..8192");
  }
  const long window = options.integer("manhattan-window");
  if (window < 1 || window > 1001 || window % 2 == 0) {
    throw rig::cli::UsageError("--manhattan-window must be odd, 1..1001");
  }
  settings.manhattan.window = static_cast<int>(window);
  settings.manhattan.thresholdDegrees = options.positive("manhattan-threshold");
  if (settings.manhattan.thresholdDegrees >= 90) {
    throw rig::cli::UsageError("--manhattan-threshold must be below 90 degrees");
  }
  settings.manhattan.eps = options.positive("manhattan-eps");

  rig::process::checkResultDirectory(options.text("out"), options.flagSet("overwrite"));
  rig::process::Capture capture;
  capture.top = readRgb8(options.text("top"));
  capture.bottom = readRgb8(options.text("bottom"));
  if (options.has("calib")) {
    // Dual-fisheye inputs: stitched and rectified with the calibration's maps, then as before.
    using rig::calibration::RigCamera;
    const std::string calib = options.text("calib");
    const rig::calibration::RigCalibration rigFile = rig::calibration::readRigFile(calib);
    capture.top = rig::calibration::stitchCameraFrame(rigFile, calib, RigCamera::Top, capture.top,
                                                      options.text("top"), true);
    capture.bottom = rig::calibration::stitchCameraFrame(
        rigFile, calib, RigCamera::Bottom, capture.bottom, options.text("bottom"), true);
    capture.baseline =
        options.has("baseline") ? options.positive("baseline") : rigFile.baselineMetres;
  } else if (options.has("baseline")) {
    capture.baseline = options.positive("baseline");
    if (capture.baseline > 10) throw rig::cli::UsageError("--baseline must be in (0, 10] metres");
  } else {
    throw rig::cli::UsageError("--baseline is required without --calib");
  }
  if (capture.top.size() != capture.bottom.size()) {
    throw rig::Error(options.text("bottom") + ": " + std::to_string(capture.bottom.cols) + "x" +
                     std::to_string(capture.bottom.rows) + " but " + options.text("top") + " is " +
                     std::to_string(capture.top.cols) + "x" + std::to_string(capture.top.rows));
  }
  if (options.has("hdr")) {
    capture.topLinear = rig::readLinearRgb(options.text("hdr"));
    if (capture.topLinear.size() != capture.top.size()) {
      throw rig::Error(options.text("hdr") + ": not the size of " + options.text("top"));
    }
  }
  if (options.has("depth")) {
    capture.depth = rig::readExr(options.text("depth"));
    if (capture.depth.type() != CV_32F || capture.depth.size() != capture.top.size()) {
      throw rig::Error(options.text("depth") + ": not a one-channel depth map the size of " +
                       options.text("top"));
    }
  }
  if (options.has("normals")) {
    const std::string path = options.text("normals");
    const bool png = path.size() > 4 && path.substr(path.size() - 4) == ".png";
    capture.normal = png ? rig::decodeNormalPng(rig::readPng(path)) : rig::readExr(path);
    if (capture.normal.type() != CV_32FC3 || capture.normal.size() != capture.top.size()) {
      throw rig::Error(path + ": not an RGB normal map the size of " + options.text("top"));
    }
  }

  std::optional<rig::rnnet::Model> model;
  std::string modelPath = options.has("model") ? options.text("model") : "";
  if (modelPath != "none") {
    if (modelPath.empty())
      modelPath =
          rig::rnnet::findShippedModel(rig::rnnet::kShippedInt8Model, "process", "pass --model");
    model.emplace(rig::rnnet::Model::load(modelPath));
    if (capture.top.rows % model->inputDivisor() != 0) {
      throw rig::Error(options.text("top") + ": height " + std::to_string(capture.top.rows) +
                       " is not a multiple of " + std::to_string(model->inputDivisor()) +
                       ", which " + modelPath + " needs (or pass --model none)");
    }
  }

  const bool quiet = options.flagSet("quiet");
  const auto progress = [quiet](const std::string& stage, int index, int count) {
    if (!quiet) std::cerr << "rig process: [" << index + 1 << "/" << count << "] " << stage << "\n";
  };
  const rig::process::ProcessResult result =
      rig::process::processCapture(capture, model ? &*model : nullptr, settings, progress);

  rig::process::WriteOptions write;
  write.overwrite = options.flagSet("overwrite");
  nlohmann::json inputs = {
      {"top", {{"path", options.text("top")}, {"sha256", rig::sha256OfFile(options.text("top"))}}},
      {"bottom",
       {{"path", options.text("bottom")}, {"sha256", rig::sha256OfFile(options.text("bottom"))}}},
  };
  // Every file that changes the result, so a folder says what it was made from.
  for (const char* file : {"hdr", "calib", "depth", "normals"}) {
    if (options.has(file)) {
      inputs[file] = {{"path", options.text(file)},
                      {"sha256", rig::sha256OfFile(options.text(file))}};
    }
  }
  if (model) inputs["model"] = {{"path", modelPath}, {"sha256", rig::sha256OfFile(modelPath)}};
  nlohmann::json parameters =
      rig::process::processParameters(settings, capture.top.rows, !capture.depth.empty());
  parameters["baseline_m"] = capture.baseline;
  write.manifest = {
      {"format", "rig-process-result"},
      {"format_version", 1},
      {"software", {{"name", "rig"}, {"version", RIG_VERSION}}},
      {"created_utc", utcNow()},
      {"size", {{"width", capture.top.cols}, {"height", capture.top.rows}}},
      {"inputs", inputs},
      {"parameters", parameters},
  };
  if (!quiet) std::cerr << "rig process: writing " << options.text("out") << "\n";
  const nlohmann::json manifest =
      rig::process::writeProcessResult(result, options.text("out"), write);
  std::cout << "rig process: wrote " << options.text("out") << " (preview: " << options.text("out")
            << "/preview.png, " << manifest["seconds"]["total"].get<double>() << " s)\n";
  return 0;
}

}  // namespace

RIG_COMMAND("process", "the whole pipeline on a top/bottom pair: depth, lighting, reflectance",
            runProcess);
