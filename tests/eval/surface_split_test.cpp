// Tests of the reflectance error split by surface on a constructed room whose parts are known.
#include "tools/eval/surface_split.h"

#include <gtest/gtest.h>

#include <map>

#include "pipeline/core/error.h"
#include "tools/eval/metrics.h"

namespace rig::eval {
namespace {

constexpr int kHeight = 8;
constexpr int kWidth = 16;

// Rows 0-1 ceiling (normal down, +y), rows 6-7 floor (normal up, -y), rows 2-5 walls (normal
// +x) with black paint in columns 0-3, one slanted column 15 ("other") and one pixel without
// a normal (row 3, column 8, "other" too).
struct Room {
  cv::Mat truth = cv::Mat(kHeight, kWidth, CV_32FC3);
  cv::Mat normals = cv::Mat(kHeight, kWidth, CV_32FC3);
};

Room makeRoom() {
  Room room;
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) {
      cv::Vec3f normal(1, 0, 0);
      float value = 0.5f + 0.02f * u;
      if (v < 2) {
        normal = {0, 1, 0};
        value = 0.8f;
      } else if (v >= 6) {
        normal = {0, -1, 0};
        value = 0.3f;
      } else if (u < 4) {
        value = 0.05f;
      } else if (u == 15) {
        normal = {0.6f, 0.5f, 0.62449980f};
      } else if (u == 8 && v == 3) {
        normal = {0, 0, 0};
      }
      room.truth.at<cv::Vec3f>(v, u) = {value, value * 0.9f, value * 0.8f};
      room.normals.at<cv::Vec3f>(v, u) = normal;
    }
  return room;
}

std::map<std::string, SurfaceError> bySurface(const std::vector<SurfaceError>& split) {
  std::map<std::string, SurfaceError> named;
  for (const SurfaceError& part : split) named[part.surface] = part;
  return named;
}

TEST(SurfaceSplit, ShareFollowsTheTruthAndAScaledCopyHasNoError) {
  const Room room = makeRoom();
  const auto split =
      bySurface(reflectanceErrorBySurface(room.truth * 0.5, room.truth, room.normals));
  ASSERT_EQ(split.size(), 5u);
  const double pixels = kHeight * kWidth;
  EXPECT_DOUBLE_EQ(split.at("ceiling").share, 32 / pixels);
  EXPECT_DOUBLE_EQ(split.at("floor").share, 32 / pixels);
  EXPECT_DOUBLE_EQ(split.at("black").share, 16 / pixels);  // black before the wall's normal
  EXPECT_DOUBLE_EQ(split.at("other").share, 5 / pixels);   // column 15 (4) and the hole
  EXPECT_DOUBLE_EQ(split.at("wall").share, 43 / pixels);
  EXPECT_NEAR(split.at("floor").truthMean, 0.3 * 2.7 / 3, 1e-6);
  EXPECT_NEAR(split.at("black").truthMean, 0.05 * 2.7 / 3, 1e-6);
  for (const auto& [name, part] : split) {
    EXPECT_NEAR(part.contribution, 0.0, 1e-12) << name;
    EXPECT_NEAR(part.predictionMean, part.truthMean, 1e-6) << name;  // after the scale of 2
  }
}

TEST(SurfaceSplit, PartsAddUpToTheSmseAndTheWrongSurfaceCarriesMost) {
  const Room room = makeRoom();
  cv::Mat prediction = room.truth.clone();
  prediction.rowRange(6, kHeight) += cv::Scalar::all(0.25);  // a floor read too light
  const std::vector<SurfaceError> split =
      reflectanceErrorBySurface(prediction, room.truth, room.normals);
  double sum = 0;
  for (const SurfaceError& part : split) sum += part.contribution;
  EXPECT_NEAR(sum, reflectanceSmse(prediction, room.truth, Region::Full), 1e-12);
  const auto named = bySurface(split);
  for (const char* other : {"ceiling", "black", "wall", "other"}) {
    EXPECT_GT(named.at("floor").contribution, 3 * named.at(other).contribution) << other;
  }
  EXPECT_GT(named.at("floor").predictionMean, named.at("floor").truthMean);
}

TEST(SurfaceSplit, RefusesNormalsOfAnotherSize) {
  const Room room = makeRoom();
  EXPECT_THROW(
      reflectanceErrorBySurface(room.truth, room.truth, cv::Mat(kHeight / 2, kWidth / 2, CV_32FC3)),
      rig::Error);
  EXPECT_THROW(reflectanceErrorBySurface(room.truth, room.truth.rowRange(0, 4), room.normals),
               rig::Error);
}

}  // namespace
}  // namespace rig::eval
