// rig synth fisheye frames and checkerboard: directions land where the lens model says.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "pipeline/core/color.h"
#include "pipeline/core/equirect.h"
#include "tools/synth/synth.h"

namespace rig::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Fisheye, KnownDirectionsLandAtTheEquidistantRadius) {
  const DualFisheye rig = makeDualFisheye(400, 195.0, {1.5, -2.0}, {-1.0, 0.5},
                                          Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const double focal = 0.98 * 200.0 / (97.5 * kPi / 180.0);
  EXPECT_NEAR(rig.front.focal, focal, 1e-9);
  // Optical axes.
  EXPECT_NEAR((*rig.front.project({0, 0, 1}) - Eigen::Vector2d(201.0, 197.5)).norm(), 0, 1e-9);
  EXPECT_NEAR((*rig.rear.project({0, 0, -1}) - Eigen::Vector2d(598.5, 200.0)).norm(), 0, 1e-9);
  // 90 degrees off axis towards camera +x: right of the front centre, left of the rear one
  // (the rear lens looks backwards). Down (+y) is down in both.
  const Eigen::Vector2d right = *rig.front.project({1, 0, 0});
  EXPECT_NEAR(right.x() - 201.0, focal * kPi / 2, 1e-9);
  EXPECT_NEAR(right.y(), 197.5, 1e-9);
  EXPECT_NEAR(rig.rear.project({1, 0, 0})->x() - 598.5, -focal * kPi / 2, 1e-9);
  const Eigen::Vector2d down = *rig.front.project({0, std::sin(0.3), std::cos(0.3)});
  EXPECT_NEAR(down.y() - 197.5, focal * 0.3, 1e-9);
  // Beyond half the field of view: not imaged.
  const double beyond = (97.5 + 1.0) * kPi / 180.0;
  EXPECT_FALSE(rig.front.project({std::sin(beyond), 0, std::cos(beyond)}).has_value());
  // Round trip through unproject.
  const Eigen::Vector3d d = Eigen::Vector3d(0.3, -0.5, 0.4).normalized();
  EXPECT_NEAR((*rig.front.unproject(*rig.front.project(d)) - d).norm(), 0, 1e-12);
}

TEST(Fisheye, MisalignmentRotatesTheLens) {
  // A lens tilted by 2 degrees about camera y sees the camera's forward axis 2 degrees off
  // centre, i.e. focal * 2 deg to the left.
  const Eigen::Vector3d tilt(0, 2.0 * kPi / 180.0, 0);
  const DualFisheye rig = makeDualFisheye(400, 195.0, {0, 0}, {0, 0}, tilt, {0, 0, 0});
  const Eigen::Vector2d p = *rig.front.project({0, 0, 1});
  EXPECT_NEAR(p.x() - 199.5, -rig.front.focal * 2.0 * kPi / 180.0, 1e-9);
  EXPECT_NEAR(p.y() - 199.5, 0.0, 1e-9);
}

TEST(Fisheye, RenderedFrameAgreesWithTheEquirectView) {
  SynthOptions options;
  options.seed = 5;
  options.height = 64;
  options.width = 128;
  options.fisheye = FisheyeSpec{};
  options.fisheye->lensSize = 96;
  options.supersample = 1;
  const SynthResult r = synthesize(options);
  ASSERT_EQ(r.topFisheye.cols, 192);
  ASSERT_EQ(r.topFisheye.rows, 96);
  const Equirect grid = Equirect::of(r.top.radiance);
  const cv::Mat top = linearToSrgb8(r.top.radiance, static_cast<float>(r.exposure));
  const cv::Mat fisheye = linearToSrgb8(r.topFisheye, static_cast<float>(r.exposure));
  // Each fisheye pixel, looked up in the equirect image at its lens direction (nearest pixel).
  double sum = 0.0;
  int count = 0, black = 0;
  for (int y = 0; y < 96; ++y) {
    for (int x = 0; x < 192; ++x) {
      const FisheyeLens& lens = x < 96 ? r.topLenses.front : r.topLenses.rear;
      const auto d = lens.unproject({x, y});
      if (!d) {
        const cv::Vec3b p = fisheye.at<cv::Vec3b>(y, x);
        if (p[0] + p[1] + p[2] == 0) ++black;
        continue;
      }
      const Eigen::Vector2d pixel = grid.pixel(*d);
      const int u = (static_cast<int>(std::lround(pixel.x())) + grid.width) % grid.width;
      const int v = std::clamp(static_cast<int>(std::lround(pixel.y())), 0, grid.height - 1);
      for (int c = 0; c < 3; ++c) {
        sum += std::fabs(double(fisheye.at<cv::Vec3b>(y, x)[c]) - top.at<cv::Vec3b>(v, u)[c]);
      }
      count += 3;
    }
  }
  EXPECT_GT(count, 3 * 0.7 * 192 * 96);  // the two circles fill most of the frame
  EXPECT_GT(black, 0);                   // outside the circles
  EXPECT_LT(sum / count, 12.0);          // nearest-pixel lookup across texture detail
}

TEST(Checkerboard, SquaresAppearWhereThePoseSaysAndCornersAlternate) {
  SynthOptions options;
  options.seed = 4;
  options.height = 256;
  options.width = 512;
  CheckerboardSpec board;
  board.columns = 7;
  board.rows = 5;
  board.square = 0.06;
  board.rotation = {0.1, -0.2, 0.05};
  board.translation = {-0.15, -0.1, 1.0};
  options.board = board;
  options.lightMap = defaultLightMapSettings(64, 2);  // lighting is not under test: keep it cheap
  options.supersample = 1;
  const SynthResult r = synthesize(options);
  const Equirect grid = Equirect::of(r.top.reflectance);
  const Eigen::Matrix3d rotation = rotationFromVector(board.rotation);
  int checked = 0;
  for (int j = -1; j < board.rows; ++j) {
    for (int i = -1; i < board.columns; ++i) {
      // Centre of the square whose top-left corner is inner corner (i, j).
      const Eigen::Vector3d centre((i + 0.5) * board.square, (j + 0.5) * board.square, 0);
      const Eigen::Vector3d point = rotation * centre + board.translation;
      const Eigen::Vector2d pixel = grid.pixel(point);
      const int u = static_cast<int>(std::lround(pixel.x())) % grid.width;
      const int v = static_cast<int>(std::lround(pixel.y()));
      EXPECT_NEAR(r.top.depth.at<float>(v, u), point.norm(), 0.02);
      const float albedo = r.top.reflectance.at<cv::Vec3f>(v, u)[1];
      const bool dark = ((i + 1) + (j + 1)) % 2 == 0;  // square (-1,-1) is dark
      if (dark) {
        EXPECT_LT(albedo, 0.1f) << i << "," << j;
      } else {
        EXPECT_GT(albedo, 0.6f) << i << "," << j;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, (board.columns + 1) * (board.rows + 1));
}

}  // namespace
}  // namespace rig::synth
