// Tests of the depth hole filling: occlusions, the polar caps, push-pull, the bilateral pass.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/depth/depth_fill.h"

namespace rig::depth {
namespace {

TEST(FillOcclusions, FillsANarrowGapAtADisparityJumpWithTheFartherSide) {
  cv::Mat depth = cv::Mat::zeros(16, 32, CV_32F);
  cv::Mat disparity = cv::Mat::zeros(16, 32, CV_32F);
  for (int v = 0; v < 16; ++v) {
    const bool near = v < 5;
    const bool hole = v >= 5 && v < 8;
    depth.at<float>(v, 3) = hole ? 0.f : (near ? 2.f : 4.f);
    disparity.at<float>(v, 3) = hole ? -1.f : (near ? 10.f : 5.f);
  }
  fillOcclusions(depth, disparity, 0.f);
  for (int v = 5; v < 8; ++v) EXPECT_FLOAT_EQ(depth.at<float>(v, 3), 4.f) << v;
}

TEST(FillOcclusions, LeavesAGapWiderThanTheJump) {
  cv::Mat depth = cv::Mat::zeros(16, 32, CV_32F);
  cv::Mat disparity = cv::Mat::zeros(16, 32, CV_32F);
  for (int v = 0; v < 16; ++v) {
    const bool hole = v >= 3 && v < 13;
    depth.at<float>(v, 0) = hole ? 0.f : (v < 3 ? 2.f : 2.2f);
    disparity.at<float>(v, 0) = hole ? -1.f : (v < 3 ? 10.f : 9.f);
  }
  fillOcclusions(depth, disparity, 2.f);
  for (int v = 3; v < 13; ++v) EXPECT_EQ(depth.at<float>(v, 0), 0.f) << v;
}

TEST(FillSmoothly, FillsEveryHoleWithinTheRangeOfItsSurroundings) {
  cv::Mat depth(32, 64, CV_32F);
  cv::randu(depth, 2.0, 3.0);
  depth(cv::Rect(10, 5, 20, 12)).setTo(0.f);
  depth(cv::Rect(50, 20, 3, 3)).setTo(0.f);
  fillSmoothly(depth);
  double low, high;
  cv::minMaxLoc(depth, &low, &high);
  EXPECT_GE(low, 2.0);
  EXPECT_LE(high, 3.0);
}

TEST(FillSmoothly, KeepsAConstantField) {
  cv::Mat depth(32, 64, CV_32F, cv::Scalar(3.f));
  depth(cv::Rect(0, 0, 64, 10)).setTo(0.f);
  fillSmoothly(depth);
  cv::Mat error = cv::abs(depth - 3.f);
  double worst;
  cv::minMaxLoc(error, nullptr, &worst);
  EXPECT_LT(worst, 1e-4);
}

TEST(FillSmoothly, LeavesAnEmptyMapEmpty) {
  cv::Mat depth = cv::Mat::zeros(8, 16, CV_32F);
  fillSmoothly(depth);
  EXPECT_EQ(cv::countNonZero(depth), 0);
}

// A round room: wall 3 m away horizontally, floor 1.5 m below, ceiling 1.2 m above.
cv::Mat roundRoom(const Equirect& grid) {
  cv::Mat depth(grid.height, grid.width, CV_32F);
  for (int v = 0; v < grid.height; ++v) {
    const double lat = grid.latitude(v);
    double d = 3.0 / std::cos(lat);
    if (lat > 0) d = std::min(d, 1.5 / std::sin(lat));
    if (lat < 0) d = std::min(d, 1.2 / -std::sin(lat));
    depth.row(v).setTo(static_cast<float>(d));
  }
  return depth;
}

TEST(FillPolarCaps, ExtendsTheFloorAndCeilingPlanesToThePoles) {
  const Equirect grid(128, 64);
  const cv::Mat truth = roundRoom(grid);
  cv::Mat depth = truth.clone();
  depth.rowRange(0, 12).setTo(0.f);
  depth.rowRange(52, 64).setTo(0.f);
  fillPolarCaps(depth);
  cv::Mat relative;
  cv::absdiff(depth, truth, relative);
  cv::divide(relative, truth, relative);
  double worst;
  cv::minMaxLoc(relative, nullptr, &worst);
  EXPECT_LT(worst, 1e-3);
  // A constant per-column fill would be off by more than 10% at the poles.
  EXPECT_GT(truth.at<float>(52, 0) / truth.at<float>(63, 0), 1.1f);
}

TEST(JointBilateral, SmoothsNoiseWithoutCrossingAnImageEdge) {
  cv::Mat guide(32, 64, CV_8UC1, cv::Scalar(20));
  guide.colRange(32, 64).setTo(220);
  cv::Mat truth(32, 64, CV_32F, cv::Scalar(2.f));
  truth.colRange(32, 64).setTo(4.f);
  cv::Mat noise(32, 64, CV_32F);
  cv::randn(noise, 0.0, 0.1);
  const cv::Mat noisy = truth + noise;
  const cv::Mat weight(32, 64, CV_32F, cv::Scalar(1.f));
  const cv::Mat smoothed = jointBilateral(noisy, guide, weight, 3, 10.0);
  const double before = cv::norm(noisy, truth, cv::NORM_L1);
  const double after = cv::norm(smoothed, truth, cv::NORM_L1);
  EXPECT_LT(after, 0.5 * before);
  double worst;
  cv::minMaxLoc(cv::abs(smoothed - truth), nullptr, &worst);
  EXPECT_LT(worst, 0.3);  // no pixel pulled towards the other side of the edge
}

TEST(JointBilateral, IgnoresNeighboursWithoutWeightAndWrapsAtTheSeam) {
  cv::Mat depth(16, 32, CV_32F, cv::Scalar(2.f));
  cv::Mat weight(16, 32, CV_32F, cv::Scalar(1.f));
  depth.at<float>(8, 10) = 100.f;
  weight.at<float>(8, 10) = 0.f;
  depth.col(31).setTo(3.f);  // seen from column 0 across the seam
  const cv::Mat guide(16, 32, CV_8UC3, cv::Scalar::all(50));
  const cv::Mat smoothed = jointBilateral(depth, guide, weight, 2, 10.0);
  EXPECT_FLOAT_EQ(smoothed.at<float>(8, 11), 2.f);
  EXPECT_GT(smoothed.at<float>(8, 0), 2.f);
}

}  // namespace
}  // namespace rig::depth
