// Tests of the gloss correction: the C++ port against the fitting script's own numbers, the
// factor's application, bad input.
#include "pipeline/refine/gloss_correction.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"

namespace rig::refine {
namespace {

const std::string kGolden = GLOSS_GOLDEN_DIR;

// A glossy noir room reduced to 64x128 (tools/shading/fit_gloss_corrector.py golden): the
// factor from the script that fitted the weights and the C++ one agree pixel by pixel, so the
// shipped weights mean in `rig process` what they were measured to do.
TEST(GlossCorrection, MatchesTheFittingScriptOnItsGoldenRoom) {
  const cv::Mat top = readExr(kGolden + "/top_linear.exr");
  const cv::Mat bottom = readExr(kGolden + "/bottom_linear.exr");
  const cv::Mat depth = readExr(kGolden + "/depth.exr");
  const cv::Mat reflectance = readExr(kGolden + "/reflectance_srgb.exr");
  const cv::Mat expected = readExr(kGolden + "/factor.exr");
  const double baseline =
      nlohmann::json::parse(std::ifstream(kGolden + "/golden.json"))["baseline"].get<double>();
  const GlossCorrection got = glossCorrection(top, bottom, depth, reflectance, baseline);
  ASSERT_EQ(got.factor.size(), expected.size());
  double worst = 0;
  for (int v = 0; v < expected.rows; ++v) {
    for (int u = 0; u < expected.cols; ++u) {
      const double e = expected.at<float>(v, u);
      worst = std::max(worst, std::abs(got.factor.at<float>(v, u) - e) / e);
    }
  }
  EXPECT_LT(worst, 2e-3) << "largest relative difference from the script's factor";
  // The room is glossy: the corrector darkens part of it, and its median is 1 by construction.
  EXPECT_GT(got.darkenedShare, 0.05);
  double low, high;
  cv::minMaxLoc(got.factor, &low, &high);
  EXPECT_LT(low, 0.8);
  EXPECT_GT(high, 1.0);
  // The split over threads does not change a value.
  const GlossCorrection alone = glossCorrection(top, bottom, depth, reflectance, baseline, 1);
  const GlossCorrection three = glossCorrection(top, bottom, depth, reflectance, baseline, 3);
  EXPECT_EQ(cv::norm(alone.factor, got.factor, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(three.factor, got.factor, cv::NORM_INF), 0.0);
}

TEST(GlossCorrection, AppliesTheFactorInSrgbAndClipsAtOne) {
  cv::Mat reflectance(2, 4, CV_32FC3);
  const float values[] = {0.02f, 0.2f, 0.5f, 0.9f};
  for (int u = 0; u < 4; ++u) {
    for (int v = 0; v < 2; ++v) reflectance.at<cv::Vec3f>(v, u) = cv::Vec3f::all(values[u]);
  }
  cv::Mat factor(2, 4, CV_32F, cv::Scalar(1.f));
  factor.row(1).setTo(0.5f);
  factor.at<float>(0, 3) = 1.6f;  // 0.9 linear is sRGB 0.95: x 1.6 clips at 1
  const cv::Mat out = applyGlossCorrection(reflectance, factor);
  for (int u = 0; u < 3; ++u) {
    EXPECT_NEAR(out.at<cv::Vec3f>(0, u)[0], values[u], 1e-5) << "factor 1 changed column " << u;
    EXPECT_NEAR(linearToSrgb(out.at<cv::Vec3f>(1, u)[1]), 0.5f * linearToSrgb(values[u]), 1e-5)
        << "factor 0.5 does not halve the sRGB value of column " << u;
  }
  EXPECT_NEAR(out.at<cv::Vec3f>(0, 3)[2], 1.f, 1e-6);
}

TEST(GlossCorrection, BadInputIsNamed) {
  const cv::Mat rgb(8, 16, CV_32FC3, cv::Scalar::all(0.3));
  const cv::Mat depth(8, 16, CV_32F, cv::Scalar(2.f));
  const cv::Mat small(4, 8, CV_32FC3, cv::Scalar::all(0.3));
  auto message = [](auto call) {
    try {
      call();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message([&] {
              glossCorrection(rgb, small, depth, rgb, 0.2);
            }).find("bottom image is 8x4 with 3 channel(s), expected 16x8 3-channel float"),
            std::string::npos);
  // A depth that is not finite somewhere is a hole, exactly as a depth of 0 there.
  cv::Mat holed = depth.clone();
  holed.at<float>(3, 5) = NAN;
  holed.at<float>(4, 9) = INFINITY;
  holed.at<float>(6, 2) = -INFINITY;
  cv::Mat zeroed = depth.clone();
  zeroed.at<float>(3, 5) = zeroed.at<float>(4, 9) = zeroed.at<float>(6, 2) = 0.f;
  const GlossCorrection patched = glossCorrection(rgb, rgb, holed, rgb, 0.2);
  EXPECT_TRUE(cv::checkRange(patched.factor));
  EXPECT_EQ(
      cv::norm(patched.factor, glossCorrection(rgb, rgb, zeroed, rgb, 0.2).factor, cv::NORM_INF),
      0.0);
  EXPECT_NE(message([&] { glossCorrection(rgb, rgb, depth, rgb, 0.0); }).find("baseline"),
            std::string::npos);
  EXPECT_NE(message([&] { glossCorrection(rgb, rgb, depth, rgb, NAN); }).find("baseline"),
            std::string::npos);
  EXPECT_NE(message([&] {
              applyGlossCorrection(rgb, cv::Mat(8, 16, CV_32F)(cv::Rect(0, 0, 8, 8)).clone());
            }).find("factor is 8x8"),
            std::string::npos);
}

}  // namespace
}  // namespace rig::refine
