// Tests of the whole pipeline on a rendered room: every output present, finite and plausible.
#include "pipeline/process/process.h"

#include <gtest/gtest.h>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "tools/eval/metrics.h"
#include "tools/synth/synth.h"

namespace rig::process {
namespace {

bool allFinite(const cv::Mat& m) {
  return cv::checkRange(m);
}

class ProcessRoom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    synth::SynthOptions options;
    options.seed = 11;
    options.width = 256;
    options.height = 128;
    room_ = new synth::SynthResult(synth::synthesize(options));
  }
  static void TearDownTestSuite() {
    delete room_;
    room_ = nullptr;
  }
  static Capture capture() {
    Capture c;
    c.top = linearToSrgb8(room_->top.radiance * room_->exposure);
    c.bottom = linearToSrgb8(room_->bottom.radiance * room_->exposure);
    c.baseline = 0.2;
    return c;
  }
  static synth::SynthResult* room_;
};
synth::SynthResult* ProcessRoom::room_ = nullptr;

TEST_F(ProcessRoom, ProducesEveryOutputFiniteAndPlausible) {
  std::vector<std::string> stages;
  const ProcessResult result =
      processCapture(capture(), nullptr, ProcessOptions{},
                     [&](const std::string& stage, int, int) { stages.push_back(stage); });
  EXPECT_EQ(stages, (std::vector<std::string>{"depth", "envlight", "rnnet", "shading", "refine",
                                              "lighting"}));
  ASSERT_EQ(result.times.size(), stages.size());
  for (const cv::Mat* m :
       {&result.depth.depth, &result.normal, &result.reflectanceCoarse, &result.reflectanceRefined,
        &result.shadingInitial, &result.shadingRefined}) {
    EXPECT_EQ(m->size(), cv::Size(256, 128));
    EXPECT_TRUE(allFinite(*m));
  }
  // Depth from stereo and normals from that depth, against the renderer's ground truth.
  const eval::DepthScores depth =
      eval::depthScores(result.depth.depth, room_->top.depth, eval::Region::Mid);
  EXPECT_LT(depth.absRel, 0.1);
  EXPECT_GT(depth.delta1, 0.9);
  EXPECT_LT(eval::normalMaeDegrees(result.normal, room_->top.normal, eval::Region::Mid), 30.0);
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

}  // namespace
}  // namespace rig::process
