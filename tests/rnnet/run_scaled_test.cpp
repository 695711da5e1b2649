// RN-Net at a reduced size: depth reduction keeps holes honest, outputs come back at full size.
#include <gtest/gtest.h>

#include <limits>

#include <opencv2/core.hpp>

#include "pipeline/core/error.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/run_mirrored.h"
#include "pipeline/rnnet/run_scaled.h"
#include "tests/rnnet/test_support.h"

namespace rig::rnnet {
namespace {

TEST(ReduceDepth, AveragesOnlyValidSamplesAndKeepsMostlyEmptyFootprintsAsHoles) {
  cv::Mat depth(2, 8, CV_32FC1, cv::Scalar(2.f));
  depth.at<float>(0, 2) = 0.f;  // block 1: one hole of four
  depth.at<float>(1, 3) = 4.f;
  depth(cv::Rect(4, 0, 2, 2)).setTo(0.f);  // block 2: all holes
  depth.at<float>(0, 6) = 0.f;             // block 3: three holes of four
  depth.at<float>(0, 7) = 0.f;
  depth.at<float>(1, 6) = 0.f;
  const cv::Mat reduced = reduceDepth(depth, cv::Size(4, 1));
  EXPECT_FLOAT_EQ(reduced.at<float>(0, 0), 2.f);
  EXPECT_NEAR(reduced.at<float>(0, 1), (2.f + 2.f + 4.f) / 3.f, 1e-5f) << "not pulled to 0";
  EXPECT_EQ(reduced.at<float>(0, 2), 0.f);
  EXPECT_EQ(reduced.at<float>(0, 3), 0.f);
}

// NaN and inf (an EXR from elsewhere) are holes like 0, not values that poison their block.
TEST(ReduceDepth, NonFiniteSamplesAreHoles) {
  cv::Mat depth(2, 8, CV_32FC1, cv::Scalar(2.f));
  depth.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(1, 3) = std::numeric_limits<float>::infinity();
  depth(cv::Rect(4, 0, 2, 2)).setTo(std::numeric_limits<float>::quiet_NaN());
  const cv::Mat reduced = reduceDepth(depth, cv::Size(4, 1));
  EXPECT_FLOAT_EQ(reduced.at<float>(0, 0), 2.f);
  EXPECT_FLOAT_EQ(reduced.at<float>(0, 1), 2.f);
  EXPECT_EQ(reduced.at<float>(0, 2), 0.f);
  EXPECT_FLOAT_EQ(reduced.at<float>(0, 3), 2.f);
}

TEST(EnlargeNormals, GivesUnitVectorsAtTheNewSize) {
  cv::Mat normal(4, 8, CV_32FC3, cv::Scalar(0, 0, -1));
  normal(cv::Rect(4, 0, 4, 4)).setTo(cv::Scalar(-1, 0, 0));
  const cv::Mat big = enlargeNormals(normal, cv::Size(16, 8));
  ASSERT_EQ(big.size(), cv::Size(16, 8));
  for (int v = 0; v < big.rows; ++v) {
    for (int u = 0; u < big.cols; ++u) EXPECT_NEAR(cv::norm(big.at<cv::Vec3f>(v, u)), 1.0, 1e-5);
  }
  EXPECT_NEAR(big.at<cv::Vec3f>(3, 0)[2], -1.f, 1e-6f);
  EXPECT_NEAR(big.at<cv::Vec3f>(3, 15)[0], -1.f, 1e-6f);
}

class RunAtHeight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new Model(Model::load(test::dataDir() + "/tiny.rnnet")); }
  static void TearDownTestSuite() { delete model_; }
  static void input(int h, int w, cv::Mat& rgb, cv::Mat& depth) {
    const Tensor t = test::goldenInput(h, w);
    rgb.create(h, w, CV_32FC3);
    depth.create(h, w, CV_32FC1);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float* p = t.f.data() + (static_cast<size_t>(y) * w + x) * 4;
        rgb.at<cv::Vec3f>(y, x) = {p[0], p[1], p[2]};
        depth.at<float>(y, x) = p[3];
      }
    }
  }
  static Model* model_;
};
Model* RunAtHeight::model_ = nullptr;

TEST_F(RunAtHeight, ReducedRunComesBackAtTheInputSizeWithUnitNormals) {
  cv::Mat rgb, depth;
  input(256, 512, rgb, depth);
  const Prediction full = model_->run(rgb, depth);
  const Prediction reduced = runAtHeight(*model_, rgb, depth, {}, 128);
  ASSERT_EQ(reduced.reflectance.size(), rgb.size());
  ASSERT_EQ(reduced.normal.size(), rgb.size());
  double worst = 0;
  for (int v = 0; v < 256; ++v) {
    for (int u = 0; u < 512; ++u) {
      worst = std::max(worst, std::abs(cv::norm(reduced.normal.at<cv::Vec3f>(v, u)) - 1.0));
    }
  }
  EXPECT_LT(worst, 1e-4);
  // It is a different run (the net saw half the pixels), yet of the same smooth input.
  EXPECT_GT(cv::norm(reduced.reflectance, full.reflectance, cv::NORM_INF), 0.0);
  EXPECT_LT(cv::norm(reduced.reflectance, full.reflectance, cv::NORM_L1) / rgb.total() / 3, 0.1);
}

TEST_F(RunAtHeight, HeightZeroOrNotBelowTheInputRunsAtTheInputSize) {
  cv::Mat rgb, depth;
  input(128, 256, rgb, depth);
  const Prediction direct = model_->run(rgb, depth);
  for (int height : {0, 128, 256}) {
    const Prediction same = runAtHeight(*model_, rgb, depth, {}, height);
    EXPECT_EQ(cv::norm(same.reflectance, direct.reflectance, cv::NORM_INF), 0.0) << height;
    EXPECT_EQ(cv::norm(same.normal, direct.normal, cv::NORM_INF), 0.0) << height;
  }
}

// The rule callers report (rig rnnet prints the size the net ran at) is the one runAtHeight uses.
TEST(EffectiveRunHeight, IsTheHeightOnlyBelowTheInputsRows) {
  EXPECT_EQ(effectiveRunHeight(256, 512), 256);
  EXPECT_EQ(effectiveRunHeight(128, 256), 128);
  EXPECT_EQ(effectiveRunHeight(256, 256), 0);
  EXPECT_EQ(effectiveRunHeight(512, 256), 0);
  EXPECT_EQ(effectiveRunHeight(0, 512), 0);
  EXPECT_EQ(effectiveRunHeight(-1, 512), 0);
}

TEST_F(RunAtHeight, AHeightTheNetCannotTakeIsOneClearError) {
  cv::Mat rgb, depth;
  input(256, 512, rgb, depth);
  try {
    runAtHeight(*model_, rgb, depth, {}, 100);
    FAIL() << "height 100 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("height 100"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("multiple of " + std::to_string(model_->inputDivisor())),
              std::string::npos)
        << e.what();
  }
}

TEST(MirrorNormals, ReversesTheColumnsAndNegatesOnlyX) {
  cv::Mat normal(1, 3, CV_32FC3);
  normal.at<cv::Vec3f>(0, 0) = {0.6f, 0.f, -0.8f};
  normal.at<cv::Vec3f>(0, 1) = {0.f, 1.f, 0.f};
  normal.at<cv::Vec3f>(0, 2) = {-0.28f, 0.96f, 0.f};
  const cv::Mat mirrored = mirrorNormals(normal);
  EXPECT_EQ(mirrored.at<cv::Vec3f>(0, 0), cv::Vec3f(0.28f, 0.96f, 0.f));
  EXPECT_EQ(mirrored.at<cv::Vec3f>(0, 1), cv::Vec3f(-0.f, 1.f, 0.f));
  EXPECT_EQ(mirrored.at<cv::Vec3f>(0, 2), cv::Vec3f(-0.6f, 0.f, -0.8f));
  EXPECT_EQ(cv::norm(mirrorNormals(mirrored), normal, cv::NORM_INF), 0.0) << "an involution";
}

TEST_F(RunAtHeight, MirrorAveragedRunIsMirrorEquivariantWithUnitNormals) {
  cv::Mat rgb, depth;
  input(256, 512, rgb, depth);
  const Prediction averaged = runMirrorAveraged(*model_, rgb, depth, {}, 128);
  ASSERT_EQ(averaged.reflectance.size(), rgb.size());
  ASSERT_EQ(averaged.normal.size(), rgb.size());
  cv::Mat mirroredRgb, mirroredDepth;
  cv::flip(rgb, mirroredRgb, 1);
  cv::flip(depth, mirroredDepth, 1);
  const Prediction ofMirror = runMirrorAveraged(*model_, mirroredRgb, mirroredDepth, {}, 128);
  cv::Mat reflectanceBack;
  cv::flip(ofMirror.reflectance, reflectanceBack, 1);
  EXPECT_LT(cv::norm(reflectanceBack, averaged.reflectance, cv::NORM_INF), 1e-5);
  EXPECT_LT(cv::norm(mirrorNormals(ofMirror.normal), averaged.normal, cv::NORM_INF), 1e-5);
  double worst = 0;
  for (int v = 0; v < 256; ++v) {
    for (int u = 0; u < 512; ++u) {
      worst = std::max(worst, std::abs(cv::norm(averaged.normal.at<cv::Vec3f>(v, u)) - 1.0));
    }
  }
  EXPECT_LT(worst, 1e-4);
  // The net itself is not mirror-symmetric, so the average is a different, nearby answer.
  const Prediction single = runAtHeight(*model_, rgb, depth, {}, 128);
  EXPECT_GT(cv::norm(single.reflectance, averaged.reflectance, cv::NORM_INF), 0.0);
  EXPECT_LT(cv::norm(single.reflectance, averaged.reflectance, cv::NORM_L1) / rgb.total() / 3, 0.1);
}

}  // namespace
}  // namespace rig::rnnet
