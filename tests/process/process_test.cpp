// Tests of the whole pipeline on a rendered room: every output present, finite and plausible.
#include "pipeline/process/process.h"
#include "pipeline/process/process_parameters.h"

#include <gtest/gtest.h>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/shipped_model.h"
#include "tests/support/rendered_room.h"
#include "tools/eval/metrics.h"

namespace rig::process {
namespace {

bool allFinite(const cv::Mat& m) {
  return cv::checkRange(m);
}

class ProcessRoom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { rendered_ = new test::RenderedRoom(11, 256, 128); }
  static void TearDownTestSuite() {
    delete rendered_;
    rendered_ = nullptr;
  }
  static Capture capture() { return rendered_->capture(); }
  static const synth::SynthResult& room() { return rendered_->room(); }
  static test::RenderedRoom* rendered_;
};
test::RenderedRoom* ProcessRoom::rendered_ = nullptr;

TEST_F(ProcessRoom, ProducesEveryOutputFiniteAndPlausible) {
  std::vector<std::string> stages;
  const ProcessResult result =
      processCapture(capture(), nullptr, ProcessOptions{},
                     [&](const std::string& stage, int, int) { stages.push_back(stage); });
  EXPECT_EQ(stages, (std::vector<std::string>{"depth", "envlight", "rnnet", "shading", "refine",
                                              "lighting"}));
  // Each stage timed, and the gloss correction and the plane flattening on their own inside the
  // refinement's step.
  std::vector<std::string> timed;
  for (const StageTime& t : result.times) timed.push_back(t.stage);
  EXPECT_EQ(timed, (std::vector<std::string>{"depth", "envlight", "rnnet", "shading", "refine",
                                             "gloss", "flatten", "lighting"}));
  EXPECT_EQ(result.gloss.factor.size(), cv::Size(256, 128));
  EXPECT_EQ(result.flattening.logField.size(), cv::Size(256, 128));
  EXPECT_GE(result.flattening.planes, 3) << "floor, ceiling and walls";
  for (const cv::Mat* m :
       {&result.depth.depth, &result.normal, &result.reflectanceCoarse, &result.reflectanceRefined,
        &result.shadingInitial, &result.shadingRefined}) {
    EXPECT_EQ(m->size(), cv::Size(256, 128));
    EXPECT_TRUE(allFinite(*m));
  }
  // Depth from stereo and normals from that depth, against the renderer's ground truth.
  const eval::DepthScores depth =
      eval::depthScores(result.depth.depth, room().top.depth, eval::Region::Mid);
  EXPECT_LT(depth.absRel, 0.1);
  EXPECT_GT(depth.delta1, 0.9);
  EXPECT_LT(eval::normalMaeDegrees(result.normal, room().top.normal, eval::Region::Mid), 30.0);
  // Refinement lowers its energy.
  ASSERT_GE(result.refineEnergy.size(), 2u);
  EXPECT_LT(result.refineEnergy.back(), result.refineEnergy.front());
  // Automatic probes in free space, each with a map and a composite that differs from the input.
  ASSERT_FALSE(result.probes.empty());
  for (const ProbeResult& probe : result.probes) {
    EXPECT_GE(probe.point.norm(), 0.5 - 1e-9);
    EXPECT_TRUE(allFinite(probe.map));
    EXPECT_GT(cv::norm(probe.composite, result.topLinear, cv::NORM_L1), 0.0);
  }
  EXPECT_EQ(result.normalSource, "depth");
}

TEST_F(ProcessRoom, RejectsBadCaptures) {
  Capture c = capture();
  c.baseline = 0;
  EXPECT_THROW(processCapture(c, nullptr, {}), Error);
  c = capture();
  c.bottom = cv::Mat(64, 128, CV_8UC3, cv::Scalar::all(0));
  EXPECT_THROW(processCapture(c, nullptr, {}), Error);
  c = capture();
  ProcessOptions options;
  options.probes = {Eigen::Vector3d(0, 0, 50)};  // far behind a wall
  EXPECT_THROW(processCapture(c, nullptr, options), Error);
}

TEST(AutomaticProbes, HalfwayToTheSurfaceOnTheHorizon) {
  cv::Mat depth(64, 128, CV_32F, cv::Scalar(4.f));
  const auto probes = automaticProbes(depth);
  ASSERT_EQ(probes.size(), 4u);
  for (const auto& p : probes) {
    EXPECT_NEAR(p.norm(), 2.0, 1e-6);
    EXPECT_NEAR(p.y(), 0.0, 0.05);
  }
  // No room at all: no probes.
  EXPECT_TRUE(automaticProbes(cv::Mat(64, 128, CV_32F, cv::Scalar(0.5f))).empty());
}

// The manifest's record follows every setting that changes the numbers, not the defaults.
TEST(ProcessParameters, RecordWhatTheRunUsed) {
  ProcessOptions options;
  const nlohmann::json defaults = processParameters(options, 512, false);
  EXPECT_EQ(defaults["matcher"], "sgm");
  EXPECT_EQ(defaults["map_height"], 512);
  EXPECT_EQ(defaults["coarse"], "net");
  EXPECT_EQ(defaults["net"]["base"], "depth");
  EXPECT_EQ(defaults["refine"]["unexplained_on"], "floors");
  EXPECT_EQ(defaults["gloss_correction"], true);
  EXPECT_EQ(defaults["gloss_correction_mode"], "auto");
  EXPECT_EQ(defaults["shading"]["occlusion_sheet_lights"], 0);
  EXPECT_FLOAT_EQ(defaults["shading"]["occlusion_sheet_depth_ratio"].get<float>(), 1.05f);
  options.depth.matcher = depth::Matcher::Sgbm;
  options.mapHeight = 128;
  options.manhattanNormals = false;
  options.coarse = ProcessOptions::CoarseReflectance::Blend;
  options.netBase = ProcessOptions::NetBase::ManhattanNet;
  options.netHeight = 0;
  options.netMirror = false;
  options.netDetail = 0.5;
  options.refine.pull = 3.f;
  options.unexplainedWhere = ProcessOptions::UnexplainedWhere::Everywhere;
  options.floorReflection.strength = 0.5f;
  options.floorReflectionForNet = false;
  options.shading.light.sheetLightsPerEdge = 6;
  const nlohmann::json changed = processParameters(options, 512, false);
  EXPECT_EQ(changed["matcher"], "sgbm");
  EXPECT_EQ(changed["gloss_correction"], false) << "auto is off on sgbm's depth";
  EXPECT_EQ(changed["gloss_correction_mode"], "auto");
  EXPECT_EQ(processParameters(options, 512, true)["gloss_correction"], true)
      << "a known depth replaces sgbm's";
  EXPECT_EQ(changed["map_height"], 128);
  EXPECT_EQ(changed["shading"]["occlusion_sheet_lights"], 6);
  EXPECT_EQ(changed["manhattan"], false);
  EXPECT_EQ(changed["coarse"], "blend");
  EXPECT_EQ(changed["net"]["base"], "manhattan-net");
  EXPECT_EQ(changed["net"]["height"], 0);
  EXPECT_EQ(changed["net"]["mirror"], false);
  EXPECT_EQ(changed["net"]["detail"], 0.5);
  EXPECT_EQ(changed["refine"]["pull"], 3.0);
  EXPECT_EQ(changed["refine"]["unexplained_on"], "all");
  EXPECT_EQ(defaults["floor_reflection"]["strength"], 0.0);
  EXPECT_EQ(changed["floor_reflection"]["strength"], 0.5);
  EXPECT_EQ(defaults["floor_reflection"]["for"], "all");
  EXPECT_EQ(changed["floor_reflection"]["for"], "refine");
}

// With the floor's reflection taken out, a varnished dark floor's reflectance comes out darker
// (closer to its paint) and nothing else changes; the image the light uses keeps it.
TEST(ProcessFloorReflection, DarkensAGlossyFloorOnly) {
  synth::SynthOptions room;
  room.seed = 9004;
  room.width = 512;
  room.height = 256;
  room.supersample = 1;
  room.specular = true;
  room.darkFloor = true;
  const synth::SynthResult rendered = synth::synthesize(room);
  Capture capture;
  capture.top = linearToSrgb8(rendered.top.radiance, static_cast<float>(rendered.exposure));
  capture.bottom = linearToSrgb8(rendered.bottom.radiance, static_cast<float>(rendered.exposure));
  capture.depth = rendered.top.depth;  // the estimator, not the stereo, is under test
  ProcessOptions options;
  options.probes = {Eigen::Vector3d(0, 0, 0.5)};
  const ProcessResult plain = processCapture(capture, nullptr, options);
  EXPECT_TRUE(plain.floorReflection.reflection.empty()) << "off by default";
  options.floorReflection.strength = 1.f;
  const ProcessResult removed = processCapture(capture, nullptr, options);
  ASSERT_FALSE(removed.floorReflection.reflection.empty());
  EXPECT_GT(removed.floorReflection.gain, 0);
  EXPECT_EQ(cv::norm(removed.topLinear, plain.topLinear, cv::NORM_INF), 0) << "the light keeps it";
  const cv::Mat& floor = removed.floorReflection.floor;
  const cv::Mat truth = rendered.top.reflectance;
  // Reflectance is scale-free: compare the floor's mean against the rest of the room's.
  auto floorToRest = [&](const cv::Mat& r) {
    return cv::mean(r, floor)[1] / cv::mean(r, ~floor)[1];
  };
  const double truthRatio = floorToRest(truth);
  const double plainRatio = floorToRest(plain.reflectanceRefined);
  const double removedRatio = floorToRest(removed.reflectanceRefined);
  std::printf("floor / rest reflectance: truth %.3f, plain %.3f, reflection removed %.3f\n",
              truthRatio, plainRatio, removedRatio);
  EXPECT_LT(removedRatio, plainRatio);
  EXPECT_LT(std::fabs(removedRatio - truthRatio), std::fabs(plainRatio - truthRatio));
  cv::Mat outside;
  cv::absdiff(removed.diffuseLinear, plain.diffuseLinear, outside);
  outside.setTo(cv::Scalar::all(0), floor);
  EXPECT_EQ(cv::norm(outside, cv::NORM_INF), 0) << "only the floor's image changes";

  // With a linear HDR top (twice the 8-bit top's scale here) the gain is the same (it is found
  // on the 8-bit pair) and the floor loses the same share of its light, in the HDR's units.
  capture.topLinear = srgbToLinear(capture.top) * 2.0;
  const ProcessResult hdr = processCapture(capture, nullptr, options);
  EXPECT_DOUBLE_EQ(hdr.floorReflection.gain, removed.floorReflection.gain);
  EXPECT_NEAR(cv::mean(hdr.diffuseLinear, floor)[1], 2 * cv::mean(removed.diffuseLinear, floor)[1],
              1e-4 * cv::mean(hdr.diffuseLinear, floor)[1]);
  EXPECT_NEAR(cv::mean(hdr.floorReflection.reflection, floor)[1],
              2 * cv::mean(removed.floorReflection.reflection, floor)[1],
              1e-2 * cv::mean(hdr.floorReflection.reflection, floor)[1])
      << "(the HDR one records what was removed: less where the image was darker than it)";
}

// The gloss correction end to end with the shipped net, on rooms it was neither fitted nor chosen
// on (seeds first + 14 of two held-out styles, at 256 rows): a noir room's glossy black wardrobes
// come out darker and its refined error drops; in a matte classic room it finds almost no gloss.
struct GlossRun {
  double off = 0, on = 0, darkened = 0;
};
// A rendered rig synth room as `rig process` sees it, and its true reflectance (sRGB).
struct RenderedCapture {
  Capture capture;
  cv::Mat truth;
};
RenderedCapture renderedCapture(uint32_t seed, synth::RoomStyle style, bool specular, int rows,
                                bool sun = false) {
  synth::SynthOptions room;
  room.seed = seed;
  room.style = style;
  room.specular = specular;
  room.sun = sun;
  room.width = 2 * rows;
  room.height = rows;
  room.supersample = 1;
  const synth::SynthResult rendered = synth::synthesize(room);
  RenderedCapture out;
  out.capture.top = linearToSrgb8(rendered.top.radiance, static_cast<float>(rendered.exposure));
  out.capture.bottom =
      linearToSrgb8(rendered.bottom.radiance, static_cast<float>(rendered.exposure));
  out.truth = linearToSrgb8(rendered.top.reflectance);
  return out;
}

double refinedSmse(const ProcessResult& result, const cv::Mat& truth) {
  return eval::reflectanceSmse(linearToSrgb8(result.reflectanceRefined), truth, eval::Region::Full);
}

GlossRun glossRun(uint32_t seed, synth::RoomStyle style, bool specular, int rows = 256) {
  const RenderedCapture rendered = renderedCapture(seed, style, specular, rows);
  const Capture& capture = rendered.capture;
  const rnnet::Model model =
      rnnet::Model::load(rnnet::findShippedModel(rnnet::kShippedInt8Model, "gloss test"));
  ProcessOptions options;
  options.probes = {Eigen::Vector3d(0, 0, 0.5)};
  // The gloss correction's own effect, as it was chosen (before the plane flattening existed).
  options.planeFlattening = false;
  EXPECT_TRUE(glossCorrectionRuns(options, false)) << "on by default with our matcher";
  const ProcessResult on = processCapture(capture, &model, options);
  options.glossCorrection = ProcessOptions::GlossMode::Off;
  const ProcessResult off = processCapture(capture, &model, options);
  EXPECT_TRUE(off.gloss.factor.empty());
  GlossRun run;
  run.off = refinedSmse(off, rendered.truth);
  run.on = refinedSmse(on, rendered.truth);
  run.darkened = on.gloss.darkenedShare;
  std::printf(
      "seed %u: refined sMSE %.5f without, %.5f with the gloss correction (%.1f %% darkened)\n",
      seed, run.off, run.on, 100 * run.darkened);
  return run;
}

// Auto is on except on the sgbm matcher's depth (measured there: 1.18x the error without it);
// an explicit mode wins over the matcher.
TEST(ProcessGlossCorrection, AutoLeavesItOutOnlyOnSgbmDepth) {
  using Mode = ProcessOptions::GlossMode;
  ProcessOptions options;
  EXPECT_EQ(options.glossCorrection, Mode::Auto);
  EXPECT_TRUE(glossCorrectionRuns(options, false));
  options.depth.matcher = depth::Matcher::Sgbm;
  EXPECT_FALSE(glossCorrectionRuns(options, false));
  EXPECT_TRUE(glossCorrectionRuns(options, true));
  options.glossCorrection = Mode::On;
  EXPECT_TRUE(glossCorrectionRuns(options, false));
  options.depth.matcher = depth::Matcher::Sgm;
  options.glossCorrection = Mode::Off;
  EXPECT_FALSE(glossCorrectionRuns(options, false));
  EXPECT_FALSE(glossCorrectionRuns(options, true));
  EXPECT_STREQ(glossModeName(Mode::Auto), "auto");
  EXPECT_STREQ(glossModeName(Mode::On), "on");
  EXPECT_STREQ(glossModeName(Mode::Off), "off");
}

TEST(ProcessGlossCorrection, DarkensAGlossyNoirRoomsErrorAway) {
  const GlossRun noir = glossRun(49014, synth::RoomStyle::Noir, true);
  EXPECT_LT(noir.on, 0.97 * noir.off);
  EXPECT_GT(noir.darkened, 0.05);
}

// On a matte room the two cameras agree: almost nothing is darkened as gloss. (Its error still
// moves, by -10 % to +21 % on single matte rooms at 256 and 512 rows, 0.5 % and 1.8 % on the
// held-out classic sets' means: the luminance features also give a mild per-pixel contrast
// change, factors 0.95-1.1 on 90 % of a classic room's pixels; pipeline/refine/README.md.)
TEST(ProcessGlossCorrection, FindsAlmostNoGlossInAMatteRoom) {
  const GlossRun matte = glossRun(9014, synth::RoomStyle::Classic, false);
  EXPECT_LT(matte.darkened, 0.02);
  EXPECT_LT(matte.on, 1.3 * matte.off);
}

// The plane flattening end to end with the shipped net, on a sun-lit noir room it was neither
// chosen nor scored on (seed first + 14). At 256 rows, where the suite can afford it under the
// sanitizers (512 rows took 4 minutes there): its blur is 4 px and the gain smaller than at the
// 512 rows it was chosen at (here 0.01087 -> 0.01066, 0.981x; 0.936x at 512 rows; the held-out
// sun noir sets 0.93x). The normals do not move.
TEST(ProcessPlaneFlattening, LowersTheRefinedErrorOfAnUnseenSunLitRoom) {
  const rnnet::Model model =
      rnnet::Model::load(rnnet::findShippedModel(rnnet::kShippedInt8Model, "flattening test"));
  const RenderedCapture rendered = renderedCapture(49114, synth::RoomStyle::Noir, true, 256, true);
  ProcessOptions options;
  options.probes = {Eigen::Vector3d(0, 0, 0.5)};
  EXPECT_TRUE(options.planeFlattening) << "on by default";
  const ProcessResult on = processCapture(rendered.capture, &model, options);
  options.planeFlattening = false;
  const ProcessResult off = processCapture(rendered.capture, &model, options);
  EXPECT_TRUE(off.flattening.logField.empty());
  const double withIt = refinedSmse(on, rendered.truth);
  const double without = refinedSmse(off, rendered.truth);
  std::printf("refined sMSE %.5f without, %.5f with the plane flattening\n", without, withIt);
  EXPECT_LT(withIt, 0.985 * without);
  EXPECT_EQ(cv::norm(on.normal, off.normal, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace rig::process
