// The manifest's record of a run's settings (see process_parameters.h).
#include "pipeline/process/process_parameters.h"

#include "pipeline/refine/gloss_correction.h"

namespace rig::process {

namespace {

const char* matcherName(depth::Matcher matcher) {
  return matcher == depth::Matcher::Sgbm ? "sgbm" : "sgm";
}

const char* coarseName(ProcessOptions::CoarseReflectance coarse) {
  switch (coarse) {
    case ProcessOptions::CoarseReflectance::Shading:
      return "shading";
    case ProcessOptions::CoarseReflectance::Blend:
      return "blend";
    case ProcessOptions::CoarseReflectance::Net:
      break;
  }
  return "net";
}

const char* netBaseName(ProcessOptions::NetBase base) {
  switch (base) {
    case ProcessOptions::NetBase::ManhattanDepth:
      return "manhattan-depth";
    case ProcessOptions::NetBase::ManhattanNet:
      return "manhattan-net";
    case ProcessOptions::NetBase::Depth:
      break;
  }
  return "depth";
}

}  // namespace

const char* glossModeName(ProcessOptions::GlossMode mode) {
  switch (mode) {
    case ProcessOptions::GlossMode::On:
      return "on";
    case ProcessOptions::GlossMode::Off:
      return "off";
    case ProcessOptions::GlossMode::Auto:
      break;
  }
  return "auto";
}

nlohmann::json processParameters(const ProcessOptions& options, int imageRows, bool depthGiven) {
  const bool floorsOnly = options.unexplainedWhere == ProcessOptions::UnexplainedWhere::Floors;
  return {{"matcher", matcherName(options.depth.matcher)},
          {"threads", options.threads},
          {"sphere_radius_m", options.sphereRadius},
          {"map_height", options.mapHeight > 0 ? options.mapHeight : imageRows},
          {"manhattan", options.manhattanNormals},
          {"coarse", coarseName(options.coarse)},
          {"shading",
           {{"occlusion_sheet_lights", options.shading.light.sheetLightsPerEdge},
            {"occlusion_sheet_depth_ratio", options.shading.light.sheetDepthRatio}}},
          {"net",
           {{"base", netBaseName(options.netBase)},
            {"height", options.netHeight},
            {"mirror", options.netMirror},
            {"detail", options.netDetail}}},
          {"floor_reflection",
           {{"strength", options.floorReflection.strength},
            {"blur_px_at_512", options.floorReflection.blurPixels},
            {"fresnel_f0", options.floorReflection.fresnelF0},
            {"edge_margin_px_at_512", options.floorReflection.edgeMarginPixels},
            {"for", options.floorReflectionForNet ? "all" : "refine"}}},
          {"gloss_correction", glossCorrectionRuns(options, depthGiven)},
          {"gloss_correction_mode", glossModeName(options.glossCorrection)},
          {"gloss_weights", refine::glossWeightsSource()},
          {"plane_flattening",
           {{"on", options.planeFlattening},
            {"sigma_px_at_512", options.flattening.sigmaPixels},
            {"edge_log", options.flattening.edgeLog},
            {"min_region_share", options.flattening.minRegionShare},
            {"axis_cosine", options.flattening.axisCosine},
            {"min_plane_share", options.flattening.minPlaneShare},
            {"feather", options.flattening.feather}}},
          {"refine",
           {{"lambda_reflectance", options.refine.lambdaReflectance},
            {"lambda_shading", options.refine.lambdaShading},
            {"pull", options.refine.pull},
            {"unexplained_clip", options.refine.unexplainedClip},
            {"unexplained_on", floorsOnly ? "floors" : "all"},
            {"outer_iterations", options.refine.outerIterations}}}};
}

}  // namespace rig::process
