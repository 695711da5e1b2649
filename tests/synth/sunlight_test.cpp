// rig synth --sun: sunlight enters only through window glass and only adds light.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "tools/synth/lightmap.h"
#include "tools/synth/sunlight.h"
#include "tools/synth/synth.h"

namespace rig::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;

int windowCount(const Scene& scene) {
  return static_cast<int>(std::count_if(scene.lights.begin(), scene.lights.end(),
                                        [](const Light& l) { return l.type == "window"; }));
}

LightMapSettings quickLightMap() {
  LightMapSettings s;
  s.roomTexel = 0.08;
  s.objectTexel = 0.08;
  s.indirectCoarsening = 2;
  s.lightSamplesPerAxis = 2;
  s.gatherDirections = 16;
  s.bounces = 1;
  return s;
}

TEST(Sunlight, AimedThroughAWindowLowInTheSkyAndNoneWithoutAWindow) {
  int withWindow = 0, without = 0;
  for (uint32_t seed = 1; seed <= 24; ++seed) {
    auto scene = generateRoom(seed, 0.2);
    const size_t primitives = scene->primitives.size();
    const bool added = addSunThroughWindow(*scene, seed);
    EXPECT_EQ(added, windowCount(*scene) > 0) << "seed " << seed;
    EXPECT_EQ(scene->primitives.size(), primitives) << "the room itself is unchanged";
    if (!added) {
      EXPECT_FALSE(scene->sun.has_value());
      ++without;
      continue;
    }
    ++withWindow;
    const Sun& sun = *scene->sun;
    EXPECT_NEAR(sun.direction.norm(), 1.0, 1e-12);
    // y is down: the light falls 5-40 degrees below the horizontal.
    const double elevation = std::asin(sun.direction.y()) * 180.0 / kPi;
    EXPECT_GE(elevation, 5.0 - 1e-9);
    EXPECT_LE(elevation, 40.0 + 1e-9);
    const Primitive& glass = scene->primitives[scene->lights[sun.window].primitive];
    EXPECT_EQ(scene->lights[sun.window].type, "window");
    EXPECT_GT(sun.direction.dot(glass.rotation.col(2)), 0.0) << "it enters the room";
    EXPECT_GE(sun.strength, 2.5);
    EXPECT_LE(sun.strength, 8.0);
  }
  EXPECT_GT(withWindow, 0);
  EXPECT_GT(without, 0);
}

// Every surface the sun's rays reach from the glass gains cos x the sun's shading in its
// direct light; surfaces facing away from the sun gain nothing.
TEST(Sunlight, LightsWhatItsRaysReachFromTheGlassAndNothingFacingAway) {
  const uint32_t seed = 3;
  auto sunny = generateClassroom(seed, 0.2);
  auto plain = generateClassroom(seed, 0.2);
  ASSERT_TRUE(addSunThroughWindow(*sunny, seed));
  const LightMap withSun(*sunny, quickLightMap());
  const LightMap withoutSun(*plain, quickLightMap());
  const Eigen::Vector3f sunShading = withSun.sunShading();
  ASSERT_GT(sunShading.minCoeff(), 0.f);
  EXPECT_EQ(withoutSun.sunShading(), Eigen::Vector3f::Zero());
  const Sun& sun = *sunny->sun;

  // Rays from the glass of every window into the room, on a grid clear of the mullions.
  int reached = 0, lit = 0;
  for (const Light& light : sunny->lights) {
    if (light.type != "window") continue;
    const Primitive& glass = sunny->primitives[light.primitive];
    if (sun.direction.dot(glass.rotation.col(2)) <= 0.0) continue;
    for (double s : {-0.7, -0.45, 0.45, 0.7}) {
      for (double t : {-0.7, -0.45, 0.45, 0.7}) {
        const Eigen::Vector3d from =
            glass.centre +
            glass.rotation * Eigen::Vector3d(s * glass.half.x(), t * glass.half.y(), 0);
        const auto hit = sunny->bvh.closestHit({from, sun.direction}, 1e-3, 1e30);
        ASSERT_TRUE(hit);
        if (sunny->primitives[hit->primitive].emits()) continue;
        Eigen::Vector3d normal = hit->normal;
        const double cosine = -normal.dot(sun.direction);
        if (cosine < 0.2) continue;  // grazing: texel interpolation dominates
        ++reached;
        const float gained = (withSun.directShading(*hit) - withoutSun.directShading(*hit)).sum();
        // Texels are bilinear: a hit near the patch's edge mixes in unlit neighbours.
        if (gained > 0.5f * static_cast<float>(cosine) * sunShading.sum()) ++lit;
        EXPECT_LT(gained, 1.01f * static_cast<float>(cosine) * sunShading.sum() + 1e-5f);
      }
    }
  }
  ASSERT_GT(reached, 8);
  EXPECT_GT(lit, reached * 3 / 4);

  // Camera rays: surfaces facing away from the sun (the ceiling among them) gain no direct light.
  int facingAway = 0;
  for (int k = 0; k < 400; ++k) {
    const double theta = kPi * (k % 20 + 0.5) / 20, phi = 2 * kPi * (k / 20 + 0.5) / 20;
    const Eigen::Vector3d direction(std::sin(theta) * std::sin(phi), -std::cos(theta),
                                    std::sin(theta) * std::cos(phi));
    const auto hit = sunny->bvh.closestHit({Eigen::Vector3d::Zero(), direction}, 1e-6, 1e30);
    if (!hit || sunny->primitives[hit->primitive].emits()) continue;
    if (hit->normal.dot(sun.direction) < 0.0) continue;
    ++facingAway;
    EXPECT_EQ(withSun.directShading(*hit), withoutSun.directShading(*hit));
  }
  EXPECT_GT(facingAway, 20);
}

SynthOptions smallClassroom(uint32_t seed, bool sun) {
  SynthOptions options;
  options.seed = seed;
  options.style = RoomStyle::Classroom;
  options.height = 48;
  options.width = 96;
  options.supersample = 1;
  options.exposure = 1.0;
  options.sun = sun;
  options.lightMap = quickLightMap();
  return options;
}

TEST(Sunlight, OnlyAddsLightAndLeavesTheReflectanceAsItWas) {
  const SynthResult plain = synthesize(smallClassroom(3, false));
  const SynthResult sunny = synthesize(smallClassroom(3, true));
  EXPECT_EQ(cv::norm(plain.top.reflectance, sunny.top.reflectance, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(plain.top.depth, sunny.top.depth, cv::NORM_INF), 0.0);
  cv::Mat gain = sunny.top.shading - plain.top.shading;
  double lowest = 0;
  cv::minMaxLoc(gain.reshape(1), &lowest);
  EXPECT_GE(lowest, -1e-6) << "sunlight never darkens a pixel";
  // A visible patch: some pixels at least 1.5x brighter, most nearly unchanged.
  int patch = 0, unchanged = 0;
  for (int v = 0; v < gain.rows; ++v) {
    for (int u = 0; u < gain.cols; ++u) {
      const cv::Vec3f before = plain.top.shading.at<cv::Vec3f>(v, u);
      const cv::Vec3f after = sunny.top.shading.at<cv::Vec3f>(v, u);
      const double ratio =
          (after[0] + after[1] + after[2]) / (before[0] + before[1] + before[2] + 1e-9);
      if (ratio > 1.5) ++patch;
      if (ratio < 1.2) ++unchanged;
    }
  }
  EXPECT_GT(patch, 10);
  EXPECT_GT(unchanged, static_cast<int>(gain.total()) / 2);
}

}  // namespace
}  // namespace rig::synth
