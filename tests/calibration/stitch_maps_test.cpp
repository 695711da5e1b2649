// Tests of the dual-fisheye stitching tables against `rig synth` renders with known lenses.
#include "pipeline/lens/stitch_maps.h"

#include <cmath>
#include <iostream>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/core/rotate.h"
#include "tools/synth/synth.h"

namespace rig::lens {
namespace {

FisheyeLens fromSynth(const synth::FisheyeLens& s) {
  FisheyeLens lens;
  lens.fovDegrees = s.fovDegrees;
  lens.focal = s.focal;
  lens.centre = s.centre;
  lens.rotation = s.rotation;
  return lens;
}

// Mean absolute sRGB-8 difference over pixels where `mask` is set.
double meanAbsSrgbDifference(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask,
                             float exposure) {
  cv::Mat diff;
  cv::absdiff(linearToSrgb8(a, exposure), linearToSrgb8(b, exposure), diff);
  const cv::Scalar mean = cv::mean(diff, mask);
  return (mean[0] + mean[1] + mean[2]) / 3.0;
}

class StitchMapsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    synth::SynthOptions options;
    options.seed = 5;
    options.height = 64;
    options.width = 128;
    options.fisheye = synth::FisheyeSpec{};
    options.fisheye->lensSize = 128;
    options.supersample = 1;
    result_ = new synth::SynthResult(synth::synthesize(options));
  }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
  }
  static synth::SynthResult* result_;
};
synth::SynthResult* StitchMapsTest::result_ = nullptr;

TEST_F(StitchMapsTest, TrueLensesReproduceSynthsEquirectView) {
  const synth::SynthResult& r = *result_;
  const Equirect grid = Equirect::of(r.top.radiance);
  const StitchMaps maps = buildStitchMaps(fromSynth(r.topLenses.front), fromSynth(r.topLenses.rear),
                                          r.topFisheye.cols, r.topFisheye.rows, grid);
  // Two 195-degree lenses see every direction.
  EXPECT_EQ(cv::countNonZero(maps.covered), grid.width * grid.height);
  const cv::Mat stitched = stitch(maps, r.topFisheye);
  ASSERT_EQ(stitched.type(), r.top.radiance.type());
  const cv::Mat all(stitched.size(), CV_8UC1, cv::Scalar(255));
  const double error =
      meanAbsSrgbDifference(stitched, r.top.radiance, all, static_cast<float>(r.exposure));
  std::cout << "stitch vs synth equirect, 128x64 from 256x128 frame: mean |sRGB8 diff| = " << error
            << "\n";
  // The frame's halves exchanged (each lens read through the other's tables) must be far worse.
  cv::Mat swappedFrame;
  cv::hconcat(r.topFisheye.colRange(128, 256), r.topFisheye.colRange(0, 128), swappedFrame);
  const double wrong = meanAbsSrgbDifference(stitch(maps, swappedFrame), r.top.radiance, all,
                                             static_cast<float>(r.exposure));
  std::cout << "  with the frame halves exchanged: " << wrong << "\n";
  EXPECT_LT(error, 6.0);
  EXPECT_GT(wrong, 3.0 * error);
}

TEST_F(StitchMapsTest, BlendWeightsFeatherOnlyInTheOverlap) {
  const synth::SynthResult& r = *result_;
  const Equirect grid(128, 64);
  const StitchMaps maps = buildStitchMaps(fromSynth(r.topLenses.front), fromSynth(r.topLenses.rear),
                                          r.topFisheye.cols, r.topFisheye.rows, grid);
  int partial = 0;
  for (int v = 0; v < grid.height; ++v) {
    for (int u = 0; u < grid.width; ++u) {
      const float w = maps.frontWeight.at<float>(v, u);
      ASSERT_GE(w, 0.f);
      ASSERT_LE(w, 1.f);
      const bool bothSee = maps.frontX.at<float>(v, u) >= 0 && maps.rearX.at<float>(v, u) >= 0;
      if (w > 0.f && w < 1.f) {
        ++partial;
        EXPECT_TRUE(bothSee);
      }
    }
  }
  // The 15-degree overlap band around the lens equator is about 13% of the sphere's pixels.
  EXPECT_GT(partial, grid.width * grid.height / 20);
  EXPECT_LT(partial, grid.width * grid.height / 3);
  // Straight ahead is the front lens only, straight behind the rear lens only.
  EXPECT_FLOAT_EQ(maps.frontWeight.at<float>(32, 64), 1.f);
  EXPECT_FLOAT_EQ(maps.frontWeight.at<float>(32, 0), 0.f);
}

TEST_F(StitchMapsTest, RectificationIsFoldedIntoTheTables) {
  const synth::SynthResult& r = *result_;
  const Equirect grid = Equirect::of(r.top.radiance);
  const FisheyeLens front = fromSynth(r.topLenses.front), rear = fromSynth(r.topLenses.rear);
  const Eigen::Matrix3d rectify =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d(0.3, 1.0, -0.2).normalized()).matrix();
  const cv::Mat plain = stitch(
      buildStitchMaps(front, rear, r.topFisheye.cols, r.topFisheye.rows, grid), r.topFisheye);
  const cv::Mat folded =
      stitch(buildStitchMaps(front, rear, r.topFisheye.cols, r.topFisheye.rows, grid, rectify),
             r.topFisheye);
  const cv::Mat all(plain.size(), CV_8UC1, cv::Scalar(255));
  const float exposure = static_cast<float>(r.exposure);
  const double right = meanAbsSrgbDifference(folded, rotateEquirect(plain, rectify), all, exposure);
  const double wrong =
      meanAbsSrgbDifference(folded, rotateEquirect(plain, rectify.transpose()), all, exposure);
  std::cout << "folded rectification vs rotateEquirect of the plain stitch: " << right
            << " (inverse rotation: " << wrong << ")\n";
  EXPECT_LT(right, 0.5 * wrong);
  EXPECT_LT(right, 8.0);
}

TEST_F(StitchMapsTest, RefusesAFrameOfAnotherSize) {
  const synth::SynthResult& r = *result_;
  const StitchMaps maps = buildStitchMaps(fromSynth(r.topLenses.front), fromSynth(r.topLenses.rear),
                                          256, 128, Equirect(64, 32));
  EXPECT_THROW(stitch(maps, cv::Mat(96, 192, CV_8UC3, cv::Scalar::all(0))), Error);
  EXPECT_NO_THROW(stitch(maps, cv::Mat(128, 256, CV_8UC3, cv::Scalar::all(0))));
}

}  // namespace
}  // namespace rig::lens
