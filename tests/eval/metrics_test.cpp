// Tests of the DESIGN.md metrics on constructed cases whose answers are known by hand.
#include "tools/eval/metrics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"

namespace rig::eval {
namespace {

constexpr int kHeight = 64;
constexpr int kWidth = 128;
constexpr double kDegrees = M_PI / 180;

cv::Vec3f toVec(const Eigen::Vector3d& v) {
  return cv::Vec3f(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}
Eigen::Vector3d toEigen(const cv::Vec3f& v) {
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

cv::Mat randomNormals(std::mt19937& rng) {
  cv::Mat normals(kHeight, kWidth, CV_32FC3);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) normals.at<cv::Vec3f>(v, u) = toVec(randomUnit(rng));
  return normals;
}

// Rotates every normal by `degrees` about its own random axis perpendicular to it, in rows
// [rowBegin, rowEnd); the other rows are copied.
cv::Mat rotatedPerPixel(const cv::Mat& normals, double degrees, std::mt19937& rng, int rowBegin,
                        int rowEnd) {
  cv::Mat out = normals.clone();
  for (int v = rowBegin; v < rowEnd; ++v)
    for (int u = 0; u < normals.cols; ++u) {
      const Eigen::Vector3d n = toEigen(normals.at<cv::Vec3f>(v, u));
      const Eigen::Vector3d axis = n.cross(randomUnit(rng)).normalized();
      out.at<cv::Vec3f>(v, u) = toVec(Eigen::AngleAxisd(degrees * kDegrees, axis) * n);
    }
  return out;
}

TEST(NormalMae, RotationAboutOneRandomAxisIsTenDegrees) {
  std::mt19937 rng(7);
  const Eigen::Vector3d axis = randomUnit(rng);
  const Eigen::Vector3d e1 = axis.unitOrthogonal();
  const Eigen::Vector3d e2 = axis.cross(e1);
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(10 * kDegrees, axis).toRotationMatrix();
  // Every ground-truth normal perpendicular to the axis, so rotating the whole map by 10
  // degrees about it turns each normal by exactly 10 degrees.
  cv::Mat gt(kHeight, kWidth, CV_32FC3), pred(kHeight, kWidth, CV_32FC3);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) {
      const double t = angle(rng);
      const Eigen::Vector3d n = std::cos(t) * e1 + std::sin(t) * e2;
      gt.at<cv::Vec3f>(v, u) = toVec(n);
      pred.at<cv::Vec3f>(v, u) = toVec(rotation * n);
    }
  EXPECT_NEAR(normalMaeDegrees(pred, gt, Region::Full), 10.0, 1e-3);
  EXPECT_NEAR(normalMaeDegrees(pred, gt, Region::Mid), 10.0, 1e-3);
}

TEST(NormalMae, EachNormalTurnedTenDegreesIsTenDegrees) {
  std::mt19937 rng(11);
  const cv::Mat gt = randomNormals(rng);
  const cv::Mat pred = rotatedPerPixel(gt, 10.0, rng, 0, kHeight);
  EXPECT_NEAR(normalMaeDegrees(pred, gt, Region::Full), 10.0, 1e-3);
  EXPECT_NEAR(normalMaeDegrees(pred, gt, Region::Mid), 10.0, 1e-3);
  // The prediction's length does not matter, only its direction.
  EXPECT_NEAR(normalMaeDegrees(pred * 3.0, gt, Region::Full), 10.0, 1e-3);
}

TEST(NormalMae, ErrorOnlyInPoleRowsLeavesMidClean) {
  std::mt19937 rng(3);
  const cv::Mat gt = randomNormals(rng);
  const Equirect grid(kWidth, kHeight);
  ASSERT_EQ(grid.midBegin(), 9);  // 72/512 of 64 rows
  ASSERT_EQ(grid.midEnd(), 55);   // 440/512 of 64 rows
  cv::Mat pred = rotatedPerPixel(gt, 10.0, rng, 0, grid.midBegin());
  pred = rotatedPerPixel(pred, 10.0, rng, grid.midEnd(), kHeight);
  const double poleShare = (grid.midBegin() + kHeight - grid.midEnd()) / double(kHeight);
  EXPECT_NEAR(normalMaeDegrees(pred, gt, Region::Full), 10.0 * poleShare, 1e-3);
  EXPECT_NEAR(normalMaeDegrees(pred, gt, Region::Mid), 0.0, 1e-3);
}

TEST(NormalMae, MissingGroundTruthSkippedMissingPredictionCountsNinety) {
  std::mt19937 rng(5);
  cv::Mat gt = randomNormals(rng);
  cv::Mat pred = gt.clone();
  // Half the rows without ground truth (zero): they must not count, whatever pred holds there.
  for (int v = 0; v < kHeight; v += 2) {
    gt.row(v).setTo(cv::Scalar(0, 0, 0));
    pred.row(v).setTo(cv::Scalar(1, 0, 0));
  }
  EXPECT_NEAR(normalMaeDegrees(pred, gt, Region::Full), 0.0, 1e-3);
  // A quarter of the valid pixels without prediction: 90 degrees each.
  for (int v = 1; v < kHeight; v += 2)
    for (int u = 0; u < kWidth; u += 4) pred.at<cv::Vec3f>(v, u) = cv::Vec3f(0, 0, 0);
  EXPECT_NEAR(normalMaeDegrees(pred, gt, Region::Full), 90.0 / 4, 1e-3);
}

TEST(NormalMae, RefusesMismatchedSizesAndEmptyGroundTruth) {
  const cv::Mat a(kHeight, kWidth, CV_32FC3, cv::Scalar(0, 0, 1));
  const cv::Mat b(kHeight / 2, kWidth / 2, CV_32FC3, cv::Scalar(0, 0, 1));
  EXPECT_THROW(normalMaeDegrees(a, b, Region::Full), Error);
  const cv::Mat none(kHeight, kWidth, CV_32FC3, cv::Scalar(0, 0, 0));
  EXPECT_THROW(normalMaeDegrees(a, none, Region::Full), Error);
}

cv::Mat randomCodes(std::mt19937& rng, int maxCode) {
  cv::Mat image(kHeight, kWidth, CV_8UC3);
  std::uniform_int_distribution<int> code(0, maxCode);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u)
      for (int c = 0; c < 3; ++c) image.at<cv::Vec3b>(v, u)[c] = static_cast<uchar>(code(rng));
  return image;
}

TEST(ReflectanceSmse, ConstantFactorScoresZero) {
  std::mt19937 rng(1);
  const cv::Mat pred = randomCodes(rng, 127);
  const cv::Mat gt = pred * 2;  // exact in 8 bits: every code <= 254
  EXPECT_NEAR(reflectanceSmse(pred, gt, Region::Full), 0.0, 1e-12);
  EXPECT_NEAR(reflectanceSmse(pred, gt, Region::Mid), 0.0, 1e-12);
  EXPECT_NEAR(reflectanceSmse(gt, pred, Region::Full), 0.0, 1e-12);
}

TEST(ReflectanceSmse, OffsetMatchesHandComputation) {
  // Half the values p = 0.2, half 0.6, g = p + 0.1: s = (0.2*0.3 + 0.6*0.7) / (0.04 + 0.36)
  // = 1.2, errors 0.24 - 0.3 = -0.06 and 0.72 - 0.7 = 0.02, sMSE = (0.0036 + 0.0004) / 2.
  cv::Mat pred(kHeight, kWidth, CV_32FC3), gt(kHeight, kWidth, CV_32FC3);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) {
      const float p = (u + v) % 2 ? 0.2f : 0.6f;
      pred.at<cv::Vec3f>(v, u) = cv::Vec3f(p, p, p);
      gt.at<cv::Vec3f>(v, u) = cv::Vec3f(p + 0.1f, p + 0.1f, p + 0.1f);
    }
  EXPECT_NEAR(reflectanceSmse(pred, gt, Region::Full), 0.002, 1e-7);
  EXPECT_NEAR(reflectanceSmse(pred, gt, Region::Mid), 0.002, 1e-7);
}

TEST(ReflectanceSmse, EightBitOffsetMatchesHandComputation) {
  // Codes p = 100 or 200, g = p + 50: s = (100*150 + 200*250) / (100^2 + 200^2) = 1.3, errors
  // -20 and +10 codes, sMSE = (400 + 100) / 2 / 255^2. Channels differ to check all are used.
  cv::Mat pred(kHeight, kWidth, CV_8UC3), gt(kHeight, kWidth, CV_8UC3);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) {
      const uchar a = 100, b = 200;
      pred.at<cv::Vec3b>(v, u) = u % 2 ? cv::Vec3b(a, b, a) : cv::Vec3b(b, a, b);
      gt.at<cv::Vec3b>(v, u) = pred.at<cv::Vec3b>(v, u) + cv::Vec3b(50, 50, 50);
    }
  // Per pixel two values of one kind and one of the other, but over all pixels half and half.
  EXPECT_NEAR(reflectanceSmse(pred, gt, Region::Full), 250.0 / (255.0 * 255.0), 1e-9);
}

TEST(ReflectanceSmse, RegionsSeeOnlyTheirRows) {
  std::mt19937 rng(2);
  const cv::Mat gt = randomCodes(rng, 255);
  cv::Mat pred = gt.clone();
  pred.rowRange(0, 4).setTo(cv::Scalar(0, 255, 0));
  EXPECT_NEAR(reflectanceSmse(pred, gt, Region::Mid), 0.0, 1e-12);
  EXPECT_GT(reflectanceSmse(pred, gt, Region::Full), 1e-3);
}

cv::Mat randomDepth(std::mt19937& rng) {
  cv::Mat depth(kHeight, kWidth, CV_32FC1);
  std::uniform_real_distribution<float> metres(1.f, 5.f);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) depth.at<float>(v, u) = metres(rng);
  return depth;
}

double rootMeanSquare(const cv::Mat& values) {
  double sum = 0;
  for (int v = 0; v < values.rows; ++v)
    for (int u = 0; u < values.cols; ++u)
      sum += double(values.at<float>(v, u)) * values.at<float>(v, u);
  return std::sqrt(sum / values.total());
}

TEST(DepthScores, TenPercentTooFar) {
  std::mt19937 rng(4);
  const cv::Mat gt = randomDepth(rng);
  const cv::Mat pred = gt * 1.1;
  const DepthScores scores = depthScores(pred, gt, Region::Full);
  EXPECT_NEAR(scores.absRel, 0.1, 1e-6);
  EXPECT_DOUBLE_EQ(scores.delta1, 1.0);
  EXPECT_DOUBLE_EQ(scores.validShare, 1.0);
  EXPECT_EQ(scores.pixels, kHeight * kWidth);
  EXPECT_NEAR(scores.rmse, 0.1 * rootMeanSquare(gt), 1e-5);
  // Beyond the 1.25 threshold no pixel is within it.
  EXPECT_DOUBLE_EQ(depthScores(gt * 1.3, gt, Region::Full).delta1, 0.0);
  EXPECT_DOUBLE_EQ(depthScores(gt / 1.3, gt, Region::Full).delta1, 0.0);
}

TEST(DepthScores, HolesCountAsZeroDepth) {
  std::mt19937 rng(6);
  const cv::Mat gt = randomDepth(rng);
  cv::Mat pred = gt.clone();
  // Left half exact, right half missing (zeros, and one NaN which also means "none").
  pred.colRange(kWidth / 2, kWidth).setTo(0);
  pred.at<float>(3, kWidth - 1) = std::numeric_limits<float>::quiet_NaN();
  const DepthScores scores = depthScores(pred, gt, Region::Full);
  EXPECT_NEAR(scores.absRel, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(scores.validShare, 0.5);
  EXPECT_DOUBLE_EQ(scores.delta1, 0.5);
  // Each hole's error is its whole ground-truth depth.
  const double missingRms = rootMeanSquare(gt.colRange(kWidth / 2, kWidth).clone());
  EXPECT_NEAR(scores.rmse, missingRms * std::sqrt(0.5), 1e-5);
}

TEST(DepthScores, ConstantOffsetAndInvalidGroundTruth) {
  std::mt19937 rng(8);
  cv::Mat gt = randomDepth(rng);
  const cv::Mat pred = gt + 0.25;
  double relative = 0;
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) relative += 0.25 / gt.at<float>(v, u);
  DepthScores scores = depthScores(pred, gt, Region::Full);
  EXPECT_NEAR(scores.rmse, 0.25, 1e-5);
  EXPECT_NEAR(scores.absRel, relative / gt.total(), 1e-6);
  // Pixels without ground truth are left out, whatever the prediction says there.
  gt.rowRange(0, kHeight / 4).setTo(0);
  gt.at<float>(kHeight - 1, 0) = std::numeric_limits<float>::infinity();
  scores = depthScores(pred, gt, Region::Full);
  EXPECT_EQ(scores.pixels, kHeight * kWidth * 3 / 4 - 1);
  EXPECT_NEAR(scores.rmse, 0.25, 1e-5);
  // Mid region: rows 9..54 of 64.
  EXPECT_EQ(depthScores(pred, randomDepth(rng), Region::Mid).pixels, (55 - 9) * kWidth);
}

TEST(DepthScores, RefusesMismatchedSizes) {
  std::mt19937 rng(9);
  const cv::Mat gt = randomDepth(rng);
  EXPECT_THROW(depthScores(gt.colRange(0, kWidth / 2).clone(), gt, Region::Full), Error);
}

TEST(LuminancePercentile, InterpolatesBetweenRanks) {
  // Grey values 0..100 (101 texels): the 99th percentile is exactly 99.
  cv::Mat grey(1, 101, CV_32FC3);
  for (int i = 0; i < 101; ++i) grey.at<cv::Vec3f>(0, 100 - i) = cv::Vec3f(i, i, i);
  EXPECT_NEAR(luminancePercentile(grey, 0.99), 99.0, 1e-9);
  // 1..100 (100 texels): position 0.99 * 99 = 98.01, between 99 and 100.
  cv::Mat ramp(1, 100, CV_32FC3);
  for (int i = 0; i < 100; ++i) ramp.at<cv::Vec3f>(0, i) = cv::Vec3f(i + 1, i + 1, i + 1);
  EXPECT_NEAR(luminancePercentile(ramp, 0.99), 99.01, 1e-6);
  // Luminance weights: pure green counts 0.7152.
  cv::Mat green(1, 1, CV_32FC3, cv::Scalar(0, 1, 0));
  EXPECT_NEAR(luminancePercentile(green, 0.99), 0.7152, 1e-7);
}

cv::Mat randomRadiance(std::mt19937& rng) {
  cv::Mat map(kHeight, kWidth, CV_32FC3);
  std::exponential_distribution<float> radiance(1.f);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u)
      map.at<cv::Vec3f>(v, u) = cv::Vec3f(radiance(rng), radiance(rng), radiance(rng));
  return map;
}

TEST(IlluminationPsnr, ScaledCopyHitsTheCap) {
  std::mt19937 rng(10);
  const cv::Mat gt = randomRadiance(rng);
  EXPECT_DOUBLE_EQ(illuminationPsnr(gt * 3.0, gt), kPsnrCapDb);
  EXPECT_DOUBLE_EQ(illuminationPsnr(gt * 0.01, gt), kPsnrCapDb);
}

TEST(IlluminationPsnr, KnownNoise) {
  // Ground truth 1 everywhere (luminance 1, so m = 1); prediction 1 +- 10% on alternate
  // texels. Least squares: s = N / (N (1 + 0.01)) = 1 / 1.01. Tone-mapped, the +10% texels
  // clip to 1 (no error); the -10% ones become (0.9 / 1.01)^(1/2.2).
  cv::Mat gt(kHeight, kWidth, CV_32FC3, cv::Scalar(1, 1, 1));
  cv::Mat pred(kHeight, kWidth, CV_32FC3);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) {
      const float x = (u + v) % 2 ? 1.1f : 0.9f;
      pred.at<cv::Vec3f>(v, u) = cv::Vec3f(x, x, x);
    }
  const double low = 1.0 - std::pow(0.9 / 1.01, 1 / 2.2);
  const double expected = 10 * std::log10(1.0 / (0.5 * low * low));
  EXPECT_NEAR(expected, 28.85, 0.01);  // the hand value, as a check on the formula above
  EXPECT_NEAR(illuminationPsnr(pred, gt), expected, 1e-4);
  // The least-squares scale makes the score blind to the prediction's exposure.
  EXPECT_NEAR(illuminationPsnr(pred * 0.25, gt), expected, 1e-4);
}

TEST(IlluminationPsnr, RefusesBlackGroundTruthAndNonFiniteValues) {
  const cv::Mat black(kHeight, kWidth, CV_32FC3, cv::Scalar(0, 0, 0));
  const cv::Mat grey(kHeight, kWidth, CV_32FC3, cv::Scalar(1, 1, 1));
  EXPECT_THROW(illuminationPsnr(grey, black), Error);
  cv::Mat bad = grey.clone();
  bad.at<cv::Vec3f>(1, 1)[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(illuminationPsnr(bad, grey), Error);
}

}  // namespace
}  // namespace rig::eval
