// The image's fine detail put back into reflectance enlarged from the net's reduced size.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/rnnet/image_detail.h"

namespace rig::rnnet {
namespace {

// A grey wall (sRGB 0.5) with a one-pixel black frame down column 20, at 32 x 64; the net's
// reduction to 16 x 32 averages the frame away, and the reflectance enlarged from that run is
// the wall's grey everywhere, frame included.
struct FramedWall {
  cv::Mat image{32, 64, CV_32FC3, cv::Scalar::all(0.5)};
  cv::Mat reflectance{32, 64, CV_32FC3, cv::Scalar::all(0.3)};
  FramedWall() { image.col(20).setTo(cv::Scalar::all(0.02)); }
};

TEST(ImageDetail, ExponentZeroChangesNothing) {
  const FramedWall wall;
  const cv::Mat out = transferImageDetail(wall.reflectance, wall.image, 16, 0.0);
  EXPECT_EQ(cv::norm(out, wall.reflectance, cv::NORM_INF), 0.0);
}

TEST(ImageDetail, DarkensTheThinFrameAndLeavesTheFlatWallAsItWas) {
  const FramedWall wall;
  const cv::Mat out = transferImageDetail(wall.reflectance, wall.image, 16, 1.0);
  ASSERT_EQ(out.size(), wall.reflectance.size());
  // Far from the frame the image is flat: the ratio is 1.
  EXPECT_NEAR(out.at<cv::Vec3f>(10, 50)[0], 0.3f, 1e-5f);
  EXPECT_NEAR(out.at<cv::Vec3f>(10, 5)[1], 0.3f, 1e-5f);
  // On the frame the image is far darker than its reduced-and-enlarged version: the ratio
  // clips at 1/5.
  EXPECT_NEAR(out.at<cv::Vec3f>(10, 20)[2], 0.3f / 5.f, 1e-5f);
  // Its neighbours are a little brighter than the blurred frame there.
  EXPECT_GT(out.at<cv::Vec3f>(10, 21)[0], 0.3f);
  EXPECT_LE(out.at<cv::Vec3f>(10, 21)[0], 1.f);
}

TEST(ImageDetail, HalfTheExponentIsTheSquareRootOfTheRatio) {
  const FramedWall wall;
  const cv::Mat full = transferImageDetail(wall.reflectance, wall.image, 16, 1.0);
  const cv::Mat half = transferImageDetail(wall.reflectance, wall.image, 16, 0.5);
  const float ratioFull = full.at<cv::Vec3f>(10, 21)[0] / 0.3f;
  const float ratioHalf = half.at<cv::Vec3f>(10, 21)[0] / 0.3f;
  EXPECT_NEAR(ratioHalf, std::sqrt(ratioFull), 1e-4f);
}

TEST(ImageDetail, ResultStaysWithinZeroAndOne) {
  cv::Mat image(16, 32, CV_32FC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(1));
  const cv::Mat reflectance(16, 32, CV_32FC3, cv::Scalar::all(0.9));
  const cv::Mat out = transferImageDetail(reflectance, image, 4, 1.0);
  double lo = 0, hi = 0;
  cv::minMaxLoc(out.reshape(1), &lo, &hi);
  EXPECT_GE(lo, 0.9 / 5 - 1e-6);
  EXPECT_LE(hi, 1.0);
  EXPECT_GT(hi, 0.95) << "bright detail did raise some pixels";
}

TEST(ImageDetail, AtTheNetsOwnSizeNothingChanges) {
  const FramedWall wall;
  const cv::Mat out = transferImageDetail(wall.reflectance, wall.image, wall.image.rows, 1.0);
  EXPECT_EQ(cv::norm(out, wall.reflectance, cv::NORM_INF), 0.0);
}

TEST(ImageDetail, RefusesMismatchedSizesAndBadExponents) {
  const FramedWall wall;
  const cv::Mat smaller(16, 32, CV_32FC3, cv::Scalar::all(0.3));
  EXPECT_THROW(transferImageDetail(smaller, wall.image, 8, 1.0), Error);
  const cv::Mat sixteenBit(32, 64, CV_16UC3, cv::Scalar::all(1000));
  EXPECT_THROW(transferImageDetail(wall.reflectance, sixteenBit, 16, 1.0), Error);
  EXPECT_THROW(transferImageDetail(wall.reflectance, wall.image, 16, -1.0), Error);
  EXPECT_THROW(transferImageDetail(wall.reflectance, wall.image, 16, NAN), Error);
}

}  // namespace
}  // namespace rig::rnnet
