// `rig eval`: scores predictions against ground truth with the metrics of DESIGN.md.
#include <iostream>

#include "tools/cli/options.h"
#include "tools/eval/evaluate.h"
#include "tools/eval/layout.h"
#include "tools/eval/report.h"
#include "tools/rig/command.h"

namespace {

constexpr const char* kSummary =
    "Scores predictions against ground truth: normal MAE, reflectance sMSE, depth AbsRel / RMSE\n"
    "/ delta1 / valid share (regions full and mid = rows 72-439 of 512), illumination-map PSNR.\n"
    "Ground truth is found in GTDIR in the rig synth layout (depth.exr, normal.exr,\n"
    "reflectance.png or reflectance.exr, probe_<i>.exr) or the lrg360 layout (depth_gt.exr,\n"
    "normal_gt.png, albedo_gt.png). Predictions are found in PREDDIR in our layout (depth.exr,\n"
    "normal.exr or normal.png, reflectance.png = coarse, reflectance_refined.png, light_<i>.exr\n"
    "scored against probe_<i>.exr) or the paper's (output_normal.png, output_albedo_coarse.png,\n"
    "output_albedo_refined.png). Explicit files replace discovery. Prediction and ground truth\n"
    "must have the same size (nothing is resampled). Missing depth counts as d = 0 (error 1).\n"
    "Normal PNGs use the lrg360 encoding; reflectance PNGs are scored on sRGB values in [0,1].\n"
    "PSNR of a perfect match is reported as the cap, 100 dB. When the ground truth has normals,\n"
    "each reflectance sMSE (full) is also split over its surfaces: black paint (truth below 0.1),\n"
    "floor, ceiling, wall and other, with the parts' shares, mean values and errors.";

int runEval(int argc, char** argv) {
  rig::cli::Options options("eval", kSummary);
  options.value("gt", "GTDIR", "folder holding the ground truth")
      .value("pred", "PREDDIR", "folder holding the predictions")
      .value("json", "FILE", "also write every number as JSON to FILE")
      .value("depth", "FILE", "predicted depth EXR (radial metres, 0 = none) instead of PREDDIR's")
      .value("normal", "FILE", "predicted normals, EXR (unit xyz) or lrg360-encoded PNG")
      .value("reflectance", "FILE", "predicted reflectance, sRGB PNG or linear EXR")
      .value("light", "FILE", "predicted illumination map EXR (needs --light-gt)")
      .value("depth-gt", "FILE", "ground-truth depth EXR instead of GTDIR's")
      .value("normal-gt", "FILE", "ground-truth normals, EXR or lrg360-encoded PNG")
      .value("reflectance-gt", "FILE", "ground-truth reflectance, sRGB PNG or linear EXR")
      .value("light-gt", "FILE", "ground-truth illumination map EXR for --light");
  if (!options.parse(argc, argv)) return 0;
  auto optional = [&](const char* name) { return options.has(name) ? options.text(name) : ""; };
  if (options.has("light") != options.has("light-gt")) {
    throw rig::cli::UsageError("--light and --light-gt must be given together");
  }
  rig::eval::EvalSources sources;
  sources.gtDir = optional("gt");
  sources.predDir = optional("pred");
  sources.depth = optional("depth");
  sources.normal = optional("normal");
  sources.reflectance = optional("reflectance");
  sources.light = optional("light");
  sources.depthGt = optional("depth-gt");
  sources.normalGt = optional("normal-gt");
  sources.reflectanceGt = optional("reflectance-gt");
  sources.lightGt = optional("light-gt");
  if (sources.gtDir.empty() && sources.depthGt.empty() && sources.normalGt.empty() &&
      sources.reflectanceGt.empty() && sources.lightGt.empty()) {
    throw rig::cli::UsageError("no ground truth: give --gt GTDIR or explicit *-gt files");
  }

  const rig::eval::EvalReport report = rig::eval::evaluate(rig::eval::discoverFiles(sources));
  // The JSON goes first, so a failure to write it is reported before anything is printed.
  if (options.has("json")) rig::eval::writeReportJson(options.text("json"), report);
  std::cout << rig::eval::formatReport(report);
  if (options.has("json")) std::cout << "\nwrote " << options.text("json") << "\n";
  return 0;
}

}  // namespace

RIG_COMMAND("eval", "score predictions against ground truth (normal, reflectance, depth, light)",
            runEval);
