// The whole processing of one rectified capture pair: depth → envlight → RN-Net → shading →
// refinement → illumination maps and sphere inserts, with time per stage.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "pipeline/depth/depth_estimation.h"
#include "pipeline/normals/manhattan.h"
#include "pipeline/refine/gloss_correction.h"
#include "pipeline/refine/plane_flattening.h"
#include "pipeline/refine/refine.h"
#include "pipeline/shading/floor_reflection.h"
#include "pipeline/shading/shading_map.h"

namespace rig::rnnet {
class Model;
}

namespace rig::process {

struct Capture {
  cv::Mat top;        // CV_8UC3 sRGB RGB, W = 2H, the reference camera
  cv::Mat bottom;     // CV_8UC3 sRGB RGB, same size, rectified (DESIGN.md)
  cv::Mat topLinear;  // optional CV_32FC3 linear HDR of the top camera (else top is linearised)
  double baseline = 0.2;
  // Optional known geometry for experiments (e.g. ground truth, to see where error comes from):
  // depth (CV_32F radial metres) replaces the stereo depth, normal (CV_32FC3 unit) replaces the
  // estimated normals (RN-Net still gives the reflectance).
  cv::Mat depth;
  cv::Mat normal;
};

// The refinement as the pipeline runs it. The pull towards the starting R and S is stronger
// than the library's default (0.5, chosen from degraded ground-truth starts): RN-Net's start is
// better than what the data term with our shading can tell. Measured end to end with the
// shipped net on 20 held-out rig synth rooms (pipeline/refine/README.md): mu = 8 was the best of
// 0.5, 2, 8 and 32 (at 8 and 32 refinement lowers the net's sMSE, at 0.5 and 2 it raises it).
inline refine::RefineOptions pipelineRefineOptions() {
  refine::RefineOptions options;
  options.pull = 8.f;
  // On the floors only (ProcessOptions::unexplainedWhere): measured on 60 held-out rooms, refined
  // sMSE 2 % lower on their mean, 3 % on the specular dark and noir sets, within 1 % elsewhere
  // (pipeline/refine/README.md).
  options.unexplainedClip = 1.5f;
  return options;
}

// Off: measured on 30 held-out rig synth rooms, 0.995 of off with the default edge margin and
// 1.005 without one, then 1.005 on 35 others. RN-Net already discounts the reflections it was
// trained with, and taking them out again makes those floors too dark
// (pipeline/shading/README.md).
inline shading::FloorReflectionOptions pipelineFloorReflectionOptions() {
  shading::FloorReflectionOptions options;
  options.strength = 0.f;
  return options;
}

struct ProcessOptions {
  depth::DepthOptions depth;
  shading::ShadingOptions shading;
  // The floor's mirror image of the room, taken out of the image before RN-Net, the coarse
  // reflectance and the refinement (pipeline/shading/floor_reflection.h); strength 0 = off.
  shading::FloorReflectionOptions floorReflection = pipelineFloorReflectionOptions();
  // Whether RN-Net (and its detail transfer) also sees the image without the reflection, or
  // only the refinement and the image / shading start do (the net was trained on images with
  // their reflections).
  bool floorReflectionForNet = true;
  refine::RefineOptions refine = pipelineRefineOptions();
  // Snap the normals (RN-Net's, or the depth's without a model) onto the room's floor/ceiling
  // and wall axes where the image agrees (pipeline/normals/manhattan.h).
  bool manhattanNormals = true;
  normals::ManhattanOptions manhattan;
  // RN-Net's normal input and base: the normals from depth (as trained), those snapped onto the
  // Manhattan axes, or a first RN-Net pass snapped (two network runs).
  enum class NetBase { Depth, ManhattanDepth, ManhattanNet };
  NetBase netBase = NetBase::Depth;
  // RN-Net runs at netHeight x 2 netHeight, the size the shipped nets were trained at, and its
  // outputs are brought back to the input size (pipeline/rnnet/run_scaled.h); 0 = at the input
  // size. Measured end to end on 20 held-out rig synth rooms rendered at 512x1024 (v2 int8):
  // refined sMSE 0.01073 at 512 rows, 0.00703 at 256; normals unchanged (4.51 degrees).
  int netHeight = 256;
  // RN-Net also run on the mirror image and the two averaged (pipeline/rnnet/run_mirrored.h):
  // one more net run (~0.15 s at 256x512). Measured end to end in the README (v4 int8).
  bool netMirror = true;
  // When the net ran reduced: the full-size image's detail put back into its enlarged
  // reflectance, (I / I enlarged from the net's size)^netDetail (pipeline/rnnet/image_detail.h);
  // 0 = plain bilinear enlargement. Chosen by a rule fixed before scoring (docs/rnnet-training.md
  // steps 3v-3w): 1 was the best of 0.25-1.25 on 30 held-out rooms (refined sMSE 0.938x of 0),
  // then scored once on 35 others: 0.984x, bedroom 0.0202 -> 0.0198, classroom 0.0086 -> 0.0090.
  double netDetail = 1.0;
  // The refinement's starting reflectance with a model: RN-Net's, or image / shading (as without
  // a model), or their per-pixel geometric mean.
  enum class CoarseReflectance { Net, Shading, Blend };
  CoarseReflectance coarse = CoarseReflectance::Net;
  // Where refine.unexplainedClip (when on) applies: every pixel, or only the floors (normals
  // within 25 degrees of up), where a glossy finish mirrors the room at grazing angles.
  enum class UnexplainedWhere { Everywhere, Floors };
  UnexplainedWhere unexplainedWhere = UnexplainedWhere::Floors;
  // The refined reflectance darkened where the two cameras disagree as glossy surfaces do
  // (pipeline/refine/gloss_correction.h). Chosen by a rule fixed beforehand (pipeline/refine/
  // README.md, "Gloss correction"): refined sMSE 0.973x on 30 held-out rig synth rooms, then
  // 0.955x on 35 others and 0.942x on 35 more; lrg360 bedroom and classroom in the README's
  // table. Auto runs it except on the sgbm matcher's depth, where it makes the reflectance worse
  // (1.18x on those last 35 rooms: that depth's noise warps the bottom image badly and reads as
  // disagreement); see glossCorrectionRuns.
  enum class GlossMode { Auto, On, Off };
  GlossMode glossCorrection = GlossMode::Auto;
  // The slow variation of the refined reflectance on each of the room's planes taken as missed
  // shading and divided out, after the gloss correction (pipeline/refine/plane_flattening.h).
  // Chosen by a rule fixed beforehand (pipeline/refine/README.md, "Plane flattening"): chosen
  // on 59 held-out rig synth rooms (0.921x their refined sMSE), then 0.941x on 35 fresh ones;
  // lrg360 bedroom 0.0193 / 0.0256 -> 0.0173 / 0.0227, past the paper's 0.0178 / 0.0233.
  bool planeFlattening = true;
  refine::PlaneFlatteningOptions flattening;
  // Illumination-map points (top camera frame, metres); empty = chosen automatically in free
  // space around the camera (see automaticProbes()).
  std::vector<Eigen::Vector3d> probes;
  int mapHeight = 0;  // illumination maps mapHeight x 2 mapHeight; 0 = input height
  // Inserted spheres, metres; 0 = 8% of the point's distance, so they look the same size from
  // the camera wherever they are (always at most a third of that distance).
  double sphereRadius = 0;
  int threads = 2;
};

struct StageTime {
  std::string stage;
  double seconds = 0;     // wall
  double cpuSeconds = 0;  // all threads of the process; on a loaded machine the fairer figure
};

struct ProbeResult {
  Eigen::Vector3d point;
  cv::Mat map;        // CV_32FC3 linear illumination map at the point
  cv::Mat composite;  // CV_32FC3 linear top image with a mirror and a diffuse sphere inserted
  double radius = 0;  // radius used for the spheres
};

struct ProcessResult {
  depth::DepthResult depth;
  cv::Mat topLinear;      // CV_32FC3, the light
  cv::Mat diffuseLinear;  // topLinear without the floor's reflection: the refinement's image
  shading::FloorReflection floorReflection;  // empty reflection when off or none was found
  cv::Mat normal;                 // CV_32FC3 unit normals (RN-Net, or from depth without a model)
  cv::Mat reflectanceCoarse;      // CV_32FC3 linear [0, 1]
  cv::Mat shadingInitial;         // CV_32FC3 from the near-field light
  cv::Mat reflectanceRefined;     // CV_32FC3 linear [0, 1], after the gloss correction and the
                                  // plane flattening when on
  refine::GlossCorrection gloss;  // empty factor when off
  refine::PlaneFlattening flattening;  // empty field when off
  cv::Mat shadingRefined;  // CV_32FC3, image ~ reflectance * shadingRefined (before the gloss
                           // correction; the plane flattening's field is moved into it)
  std::vector<ProbeResult> probes;
  std::vector<StageTime> times;
  std::vector<double> refineEnergy;
  double refineDataShare = 0;  // share of pixels the refinement's data term kept
  shading::ShadingStats shadingStats;
  std::string normalSource;        // "rnnet int8", "rnnet float" or "depth"
  double manhattanShare = 0;       // share of pixels snapped onto an axis (0 when not snapping)
  double manhattanYawDegrees = 0;  // the wall axes' yaw, when snapped
};

// Called before each stage: its name, its index and the number of stages.
using Progress = std::function<void(const std::string& stage, int index, int count)>;

// model may be null: normals then come from the depth geometry and the coarse reflectance is
// image / shading. Throws rig::Error for mismatched or malformed inputs (naming them).
ProcessResult processCapture(const Capture& capture, const rnnet::Model* model,
                             const ProcessOptions& options, const Progress& progress = {});

// Whether the gloss correction runs for these options: On and Off as set; Auto runs it unless the
// depth comes from the sgbm matcher (depthGiven: a known depth replaces the matcher's, and the
// correction helps with it: 0.915x with ground-truth depth on the same rooms).
bool glossCorrectionRuns(const ProcessOptions& options, bool depthGiven);

// Points for illumination maps when none are given: on the horizon at four yaws (0, 90, 180,
// 270 degrees), halfway to the scene surface in that direction but at least 0.5 m from the
// camera where the room allows; points without such room are skipped.
std::vector<Eigen::Vector3d> automaticProbes(const cv::Mat& depth);

}  // namespace rig::process
