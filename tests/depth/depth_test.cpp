// Tests of the depth stage on ray-traced pairs with known depth: accuracy, seam, checks, input.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/stereo_geometry.h"
#include "pipeline/depth/depth_estimation.h"
#include "tests/depth/synthetic_pair.h"
#include "tools/eval/metrics.h"

namespace rig::depth {
namespace {

constexpr double kPi = 3.14159265358979323846;
// At 128 rows a 0.2 m baseline gives only ~3 rows of disparity at 2 m; a longer one keeps the
// small test images informative.
constexpr double kBaseline = 0.5;
constexpr int kRows = 128;

const testing::SyntheticPair& roomPair() {
  static const testing::SyntheticPair pair = testing::renderSyntheticPair(kRows, kBaseline);
  return pair;
}

bool allFinite(const cv::Mat& image) {
  return cv::checkRange(image, true, nullptr);
}

TEST(DisparityRange, ReachesTheNearestDepthAtTheEquatorInWholeBlocks) {
  const int range = disparityRange(512, 0.2, 0.5);
  EXPECT_EQ(range % 16, 0);
  const double needed = disparityFromDepth(kPi / 2, 0.5, 0.2) * 512 / kPi;
  EXPECT_GT(range, needed);
  EXPECT_LT(range, needed + 17);
  // Nearer objects or a longer baseline need more rows.
  EXPECT_GT(disparityRange(512, 0.2, 0.3), range);
  EXPECT_GT(disparityRange(512, 0.4, 0.5), range);
}

TEST(EstimateDepth, RecoversTheDepthOfATexturedRoom) {
  const auto& pair = roomPair();
  const DepthResult ours = estimateDepth(pair.top, pair.bottom, kBaseline);
  const eval::DepthScores mid = eval::depthScores(ours.depth, pair.depth, eval::Region::Mid);
  const eval::DepthScores full = eval::depthScores(ours.depth, pair.depth, eval::Region::Full);
  RecordProperty("absRelMid", std::to_string(mid.absRel));
  EXPECT_LT(mid.absRel, 0.04);   // measured 0.024
  EXPECT_GT(mid.delta1, 0.97);   // measured 0.993
  EXPECT_LT(full.absRel, 0.04);  // measured 0.023
  EXPECT_DOUBLE_EQ(full.validShare, 1.0);
}

TEST(EstimateDepth, BeatsTheStereoSgbmBaseline) {
  const auto& pair = roomPair();
  DepthOptions baseline;
  baseline.matcher = Matcher::Sgbm;
  const double ours = eval::depthScores(estimateDepth(pair.top, pair.bottom, kBaseline).depth,
                                        pair.depth, eval::Region::Mid)
                          .absRel;
  const double sgbm =
      eval::depthScores(estimateDepth(pair.top, pair.bottom, kBaseline, baseline).depth, pair.depth,
                        eval::Region::Mid)
          .absRel;
  EXPECT_LT(ours, sgbm);
}

TEST(EstimateDepth, HalfTurnOfTheSceneGivesTheSameDepthTurned) {
  const auto& pair = roomPair();
  // Rolling both images by half the width moves the seam to the middle of the scene.
  auto roll = [](const cv::Mat& image) {
    const int half = image.cols / 2;
    cv::Mat rolled;
    cv::hconcat(image.colRange(half, image.cols), image.colRange(0, half), rolled);
    return rolled;
  };
  const cv::Mat straight = estimateDepth(pair.top, pair.bottom, kBaseline).depth;
  const cv::Mat turned = estimateDepth(roll(pair.top), roll(pair.bottom), kBaseline).depth;
  const cv::Mat back = roll(turned);
  cv::Mat relative;
  cv::absdiff(straight, back, relative);
  cv::divide(relative, straight, relative);
  const double mean = cv::mean(relative)[0];
  const double agreeing = cv::countNonZero(relative < 0.01) / static_cast<double>(relative.total());
  EXPECT_LT(mean, 0.002);
  EXPECT_GT(agreeing, 0.99);
  // The seam columns themselves match as well as the rest.
  cv::Mat seamColumns;
  cv::hconcat(relative.colRange(0, 2), relative.colRange(relative.cols - 2, relative.cols),
              seamColumns);
  EXPECT_LT(cv::mean(seamColumns)[0], 0.005);
}

TEST(EstimateDepth, MarksOcclusionsUnmeasuredAndFillsThemWithBackground) {
  const auto& pair = roomPair();
  const DepthResult ours = estimateDepth(pair.top, pair.bottom, kBaseline);
  const Equirect grid = Equirect::of(pair.top);
  int occluded = 0, rejected = 0, background = 0;
  for (int v = grid.midBegin(); v < grid.midEnd(); ++v) {
    for (int u = 0; u < grid.width; ++u) {
      if (!pair.occluded.at<uint8_t>(v, u)) continue;
      ++occluded;
      if (!ours.measured.at<uint8_t>(v, u)) ++rejected;
      if (std::abs(ours.depth.at<float>(v, u) / pair.depth.at<float>(v, u) - 1.f) < 0.15f) {
        ++background;
      }
    }
  }
  ASSERT_GT(occluded, 20);                // the scene has an occlusion worth testing
  EXPECT_GT(rejected, 0.7 * occluded);    // measured 88%
  EXPECT_GT(background, 0.6 * occluded);  // measured 79%
}

TEST(EstimateDepth, OutputsAreFiniteAndConfidenceIsAShare) {
  const auto& pair = roomPair();
  for (const Matcher matcher : {Matcher::Sgm, Matcher::Sgbm}) {
    DepthOptions options;
    options.matcher = matcher;
    const DepthResult result = estimateDepth(pair.top, pair.bottom, kBaseline, options);
    EXPECT_TRUE(allFinite(result.depth));
    EXPECT_TRUE(allFinite(result.confidence));
    double low, high;
    cv::minMaxLoc(result.confidence, &low, &high);
    EXPECT_GE(low, 0.0);
    EXPECT_LE(high, 1.0);
    cv::minMaxLoc(result.depth, &low, &high);
    EXPECT_GE(low, 0.0);
    if (matcher == Matcher::Sgm) {
      EXPECT_GT(low, 0.0);  // every pixel filled
    }
  }
}

TEST(EstimateDepth, TexturelessAndBlackPairsGiveFiniteOutput) {
  for (const int level : {0, 128, 255}) {
    const cv::Mat flat(32, 64, CV_8UC3, cv::Scalar::all(level));
    const DepthResult result = estimateDepth(flat, flat, 0.2);
    EXPECT_TRUE(allFinite(result.depth)) << level;
    EXPECT_TRUE(allFinite(result.confidence)) << level;
    double low, high;
    cv::minMaxLoc(result.depth, &low, &high);
    EXPECT_GE(low, 0.0) << level;
  }
}

TEST(EstimateDepth, RejectsBadInput) {
  const cv::Mat image(32, 64, CV_8UC3, cv::Scalar::all(90));
  const cv::Mat smaller(16, 32, CV_8UC3, cv::Scalar::all(90));
  const cv::Mat square(32, 32, CV_8UC3, cv::Scalar::all(90));
  const cv::Mat floating(32, 64, CV_32FC3, cv::Scalar::all(0.5));
  EXPECT_THROW(estimateDepth(image, smaller, 0.2), Error);
  EXPECT_THROW(estimateDepth(square, square, 0.2), Error);
  EXPECT_THROW(estimateDepth(cv::Mat(), image, 0.2), Error);
  EXPECT_THROW(estimateDepth(floating, floating, 0.2), Error);
  EXPECT_THROW(estimateDepth(image, image, 0.0), Error);
  EXPECT_THROW(estimateDepth(image, image, -0.2), Error);
  EXPECT_THROW(estimateDepth(image, image, std::nan("")), Error);
  EXPECT_THROW(estimateDepth(image, image, INFINITY), Error);
  DepthOptions noRange;
  noRange.minDepth = 0.0;
  EXPECT_THROW(estimateDepth(image, image, 0.2, noRange), Error);
}

}  // namespace
}  // namespace rig::depth
