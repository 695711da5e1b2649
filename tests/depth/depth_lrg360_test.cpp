// Our matcher against StereoSGBM on the lrg360 synthetic scenes (skipped when the data is absent).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/core/image_io.h"
#include "pipeline/depth/depth_estimation.h"
#include "tools/eval/metrics.h"

namespace rig::depth {
namespace {

class Lrg360Depth : public ::testing::TestWithParam<const char*> {};

TEST_P(Lrg360Depth, OursBeatsStereoSgbmOnAbsRel) {
  const std::string dir = std::string(RIG_SHARED_DATA_DIR) + "/lrg360/synthetic/" + GetParam();
  if (!std::filesystem::exists(dir + "/depth_gt.exr")) GTEST_SKIP() << dir << " not present";
  const cv::Mat top = readPng(dir + "/up.png");
  const cv::Mat bottom = readPng(dir + "/down.png");
  const cv::Mat truth = readExr(dir + "/depth_gt.exr");
  constexpr double kBaseline = 0.20;  // measured for these scenes, ../shared/data/README.md
  DepthOptions sgbm;
  sgbm.matcher = Matcher::Sgbm;
  const eval::DepthScores ours =
      eval::depthScores(estimateDepth(top, bottom, kBaseline).depth, truth, eval::Region::Mid);
  const eval::DepthScores baseline = eval::depthScores(
      estimateDepth(top, bottom, kBaseline, sgbm).depth, truth, eval::Region::Mid);
  RecordProperty("ours_absrel_mid", std::to_string(ours.absRel));
  RecordProperty("sgbm_absrel_mid", std::to_string(baseline.absRel));
  EXPECT_LT(ours.absRel, baseline.absRel);
  EXPECT_GT(ours.delta1, baseline.delta1);
  EXPECT_DOUBLE_EQ(ours.validShare, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Lrg360Depth, ::testing::Values("bedroom", "classroom"));

}  // namespace
}  // namespace rig::depth
