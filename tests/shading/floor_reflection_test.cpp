// The floor's mirror image against rig synth's truth: a varnished dark floor's reflection
// (radiance minus reflectance x shading) is found and taken out; a matte floor keeps its image.
#include "pipeline/shading/floor_reflection.h"

#include <cmath>

#include <gtest/gtest.h>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "tools/synth/synth.h"

namespace rig::shading {
namespace {

constexpr float kFloorCosine = 0.95f;  // the truth's floor: normals this close to straight up
constexpr double kBaseline = 0.2;      // rig synth's default

synth::SynthResult render(bool specular) {
  synth::SynthOptions options;
  options.seed = 9004;
  options.width = 512;
  options.height = 256;
  options.supersample = 1;
  options.specular = specular;
  options.darkFloor = true;
  return synth::synthesize(options);
}

// Each room is rendered once per test process, and only when a test asks for it.
const synth::SynthResult& renderRoom(bool specular) {
  if (specular) {
    static const synth::SynthResult glossy = render(true);
    return glossy;
  }
  static const synth::SynthResult matte = render(false);
  return matte;
}

// What the pipeline works on: a camera's 8-bit sRGB, linearised (highlights clipped).
cv::Mat cameraLinear(const cv::Mat& radiance, double exposure) {
  return srgbToLinear(linearToSrgb8(radiance, static_cast<float>(exposure)));
}

// Sum over the truth's floor pixels (normal up, in the lower half) and channels of |a - b|.
double floorDifference(const cv::Mat& a, const cv::Mat& b, const cv::Mat& normal) {
  double sum = 0;
  for (int v = a.rows / 2; v < a.rows; ++v) {
    for (int u = 0; u < a.cols; ++u) {
      if (normal.at<cv::Vec3f>(v, u)[1] > -kFloorCosine) continue;
      const cv::Vec3f d = a.at<cv::Vec3f>(v, u) - b.at<cv::Vec3f>(v, u);
      sum += std::fabs(d[0]) + std::fabs(d[1]) + std::fabs(d[2]);
    }
  }
  return sum;
}

double floorSum(const cv::Mat& a, const cv::Mat& normal) {
  return floorDifference(a, cv::Mat::zeros(a.size(), a.type()), normal);
}

TEST(FloorReflection, TakesOutMuchOfAVarnishedFloorsMirrorImage) {
  const synth::SynthResult& room = renderRoom(true);
  const synth::EquirectLayers& top = room.top;
  const cv::Mat diffuse = top.reflectance.mul(top.shading) * room.exposure;
  const cv::Mat image = cameraLinear(top.radiance, room.exposure);
  const FloorReflection found = estimateFloorReflection(
      image, cameraLinear(room.bottom.radiance, room.exposure), kBaseline, top.depth, top.normal);
  ASSERT_FALSE(found.reflection.empty());
  EXPECT_NEAR(found.floorHeight, room.scene->room.floorY, 0.02);
  const double before = floorDifference(image, diffuse, top.normal);
  const double after =
      floorDifference(removeReflection(image, found.reflection), diffuse, top.normal);
  const double trueShare = before / floorSum(image, top.normal);
  std::printf(
      "floor at %.2f m, gain %.2f, reflected share %.2f (truth %.2f); |I - diffuse| on "
      "the floor %.1f -> %.1f\n",
      found.floorHeight, found.gain, found.reflectedShare, trueShare, before, after);
  // The truth's specular part includes a rough sheen proportional to the shading, which no
  // method can tell from paint; the mirror image is most of the rest.
  EXPECT_LT(after, 0.85 * before) << "at least 15 % of the floor's specular error is gone";
  EXPECT_GT(found.reflectedShare, 0.25 * trueShare);
  EXPECT_LT(found.reflectedShare, trueShare) << "never more than all the specular light";
}

TEST(FloorReflection, LeavesAMatteFloorAlmostUntouched) {
  const synth::SynthResult& room = renderRoom(false);
  const synth::EquirectLayers& top = room.top;
  const cv::Mat image = cameraLinear(top.radiance, room.exposure);
  const FloorReflection found = estimateFloorReflection(
      image, cameraLinear(room.bottom.radiance, room.exposure), kBaseline, top.depth, top.normal);
  const double removed = found.reflection.empty() ? 0 : floorSum(found.reflection, top.normal);
  const double seen = floorSum(image, top.normal);
  std::printf("matte floor: gain %.2f, %.1f %% of the floor's image removed\n", found.gain,
              100 * removed / seen);
  EXPECT_LT(removed, 0.02 * seen);
}

TEST(FloorReflection, StrengthScalesTheFitAndZeroTurnsItOff) {
  const synth::SynthResult& room = renderRoom(true);
  const synth::EquirectLayers& top = room.top;
  const cv::Mat image = cameraLinear(top.radiance, room.exposure);
  const cv::Mat bottom = cameraLinear(room.bottom.radiance, room.exposure);
  FloorReflectionOptions options;
  const FloorReflection full =
      estimateFloorReflection(image, bottom, kBaseline, top.depth, top.normal, options);
  options.strength = 0.5f;
  const FloorReflection half =
      estimateFloorReflection(image, bottom, kBaseline, top.depth, top.normal, options);
  ASSERT_FALSE(full.reflection.empty());
  EXPECT_NEAR(half.gain, 0.5 * full.gain, 1e-9 * full.gain);
  EXPECT_NEAR(cv::sum(half.reflection)[1], 0.5 * cv::sum(full.reflection)[1],
              1e-4 * cv::sum(full.reflection)[1]);
  options.strength = 0.f;
  const FloorReflection off =
      estimateFloorReflection(image, bottom, kBaseline, top.depth, top.normal, options);
  EXPECT_TRUE(off.reflection.empty());
  EXPECT_EQ(off.gain, 0);
}

TEST(FloorReflection, NoFloorNoReflection) {
  // A sphere of radius 3 around the camera: nothing faces up below it at one height.
  const int h = 32;
  cv::Mat image(h, 2 * h, CV_32FC3, cv::Scalar::all(0.5));
  cv::Mat depth(h, 2 * h, CV_32F, cv::Scalar(3.f));
  cv::Mat normals(h, 2 * h, CV_32FC3, cv::Scalar(1, 0, 0));
  const FloorReflection found = estimateFloorReflection(image, image, 0.2, depth, normals);
  EXPECT_TRUE(found.reflection.empty());
  EXPECT_EQ(found.floorHeight, 0);
  const cv::Mat same = removeReflection(image, found.reflection);
  EXPECT_EQ(cv::norm(same, image, cv::NORM_INF), 0);
}

TEST(FloorReflection, RefusesMalformedInputs) {
  const int h = 16;
  const cv::Mat image(h, 2 * h, CV_32FC3, cv::Scalar::all(0.5));
  const cv::Mat depth(h, 2 * h, CV_32F, cv::Scalar(2.f));
  const cv::Mat normals(h, 2 * h, CV_32FC3, cv::Scalar(0, -1, 0));
  EXPECT_THROW(estimateFloorReflection(image, image, 0.2, cv::Mat(h, h, CV_32F), normals), Error);
  EXPECT_THROW(estimateFloorReflection(image, image, 0.2, depth, cv::Mat(h, 2 * h, CV_32F)), Error);
  EXPECT_THROW(estimateFloorReflection(image, cv::Mat(h, h, CV_32FC3), 0.2, depth, normals), Error);
  EXPECT_THROW(estimateFloorReflection(image, image, 0.0, depth, normals), Error);
  cv::Mat gray(h, 2 * h, CV_32F, cv::Scalar(0.5));
  EXPECT_THROW(estimateFloorReflection(gray, image, 0.2, depth, normals), Error);
  FloorReflectionOptions bad;
  bad.strength = -1.f;
  EXPECT_THROW(estimateFloorReflection(image, image, 0.2, depth, normals, bad), Error);
  bad = {};
  bad.fresnelF0 = 2.f;
  EXPECT_THROW(estimateFloorReflection(image, image, 0.2, depth, normals, bad), Error);
  EXPECT_THROW(removeReflection(image, cv::Mat(h, h, CV_32FC3)), Error);
}

}  // namespace
}  // namespace rig::shading
