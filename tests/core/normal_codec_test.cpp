// Tests of the normal PNG encoding shared with the lrg360 data.
#include "pipeline/core/normal_codec.h"

#include <gtest/gtest.h>

namespace rig {
namespace {

TEST(NormalCodec, RoundTripWithinQuantisation) {
  cv::Mat normals(4, 8, CV_32FC3);
  cv::randn(normals, 0, 1);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 8; ++u)
      normals.at<cv::Vec3f>(v, u) = cv::normalize(normals.at<cv::Vec3f>(v, u));
  const cv::Mat back = decodeNormalPng(encodeNormalPng(normals));
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 8; ++u) {
      const double cosAngle = back.at<cv::Vec3f>(v, u).dot(normals.at<cv::Vec3f>(v, u));
      EXPECT_GT(cosAngle, std::cos(1.0 * M_PI / 180));  // 8 bits: well under a degree
    }
}

TEST(NormalCodec, AxisMappingMatchesLrg360) {
  // A floor seen from above faces up: n = (0, -1, 0) -> m = (0, 1, 0) -> PNG (128, 255, 128).
  cv::Mat up(1, 2, CV_32FC3, cv::Scalar(0, -1, 0));
  const cv::Vec3b code = encodeNormalPng(up).at<cv::Vec3b>(0, 0);
  EXPECT_EQ(code, cv::Vec3b(128, 255, 128));
  // A wall to the right facing left: n = (-1, 0, 0) -> m = (0, 0, 1).
  cv::Mat left(1, 2, CV_32FC3, cv::Scalar(-1, 0, 0));
  EXPECT_EQ(encodeNormalPng(left).at<cv::Vec3b>(0, 0), cv::Vec3b(128, 128, 255));
  cv::Mat black(1, 2, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_EQ(decodeNormalPng(black).at<cv::Vec3f>(0, 0), cv::Vec3f(0, 0, 0));
}

TEST(NormalCodec, KeepsAntiAliasedCodesAndDropsBlackAndGrey) {
  // An average of two normals 100 degrees apart (|m| = cos 50 = 0.64) keeps its mean direction.
  const cv::Vec3f a(0, 0, 1), b(std::sin(100 * M_PI / 180), 0, std::cos(100 * M_PI / 180));
  cv::Mat blend(1, 3, CV_32FC3);
  blend.at<cv::Vec3f>(0, 0) = (a + b) * 0.5f;
  cv::Mat png = encodeNormalPng(blend);
  png.at<cv::Vec3b>(0, 1) = cv::Vec3b(0, 0, 0);
  png.at<cv::Vec3b>(0, 2) = cv::Vec3b(128, 128, 128);
  const cv::Mat decoded = decodeNormalPng(png);
  EXPECT_GT(decoded.at<cv::Vec3f>(0, 0).dot(cv::normalize((a + b) * 0.5f)), std::cos(M_PI / 180));
  EXPECT_EQ(decoded.at<cv::Vec3f>(0, 1), cv::Vec3f(0, 0, 0));
  EXPECT_EQ(decoded.at<cv::Vec3f>(0, 2), cv::Vec3f(0, 0, 0));
}

}  // namespace
}  // namespace rig
