// rig synth --sun: sunlight enters only through window glass and only adds light.
#include <algorithm>
#include <cmath>
#include <cstdio>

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

// --sun-tall-window: the same window, the same wall position and width, its glass now from just
// above the floor to just below the ceiling; the sun is lower (3-25 degrees) from the same azimuth.
TEST(Sunlight, TallWindowSpansTheRoomsHeightUnderALowerSunFromTheSameSide) {
  int checked = 0;
  for (uint32_t seed = 1; seed <= 24; ++seed) {
    auto ordinary = generateRoom(seed, 0.2);
    auto tall = generateRoom(seed, 0.2);
    if (!addSunThroughWindow(*ordinary, seed)) continue;
    ASSERT_TRUE(addSunThroughWindow(*tall, seed, true));
    ++checked;
    ASSERT_EQ(tall->sun->window, ordinary->sun->window);
    const Primitive& before =
        ordinary->primitives[ordinary->lights[ordinary->sun->window].primitive];
    const Primitive& after = tall->primitives[tall->lights[tall->sun->window].primitive];
    EXPECT_NEAR(after.centre.y() - after.half.y(), tall->room.ceilingY + 0.12, 1e-9);
    EXPECT_NEAR(after.centre.y() + after.half.y(), tall->room.floorY - 0.03, 1e-9);
    EXPECT_GT(after.half.y(), before.half.y() + 0.3) << "seed " << seed;
    EXPECT_EQ(after.half.x(), before.half.x());
    EXPECT_EQ(after.centre.x(), before.centre.x());
    EXPECT_EQ(after.centre.z(), before.centre.z());
    EXPECT_EQ(tall->primitives.size(), ordinary->primitives.size());
    const double elevation = std::asin(tall->sun->direction.y()) * 180.0 / kPi;
    EXPECT_GE(elevation, 3.0 - 1e-9);
    EXPECT_LE(elevation, 25.0 + 1e-9);
    const Eigen::Vector2d sideways(tall->sun->direction.x(), tall->sun->direction.z());
    const Eigen::Vector2d sidewaysBefore(ordinary->sun->direction.x(),
                                         ordinary->sun->direction.z());
    EXPECT_NEAR(sideways.normalized().dot(sidewaysBefore.normalized()), 1.0, 1e-9);
    // The BVH was rebuilt: a ray through the stretched glass's new lower part hits it.
    const Eigen::Vector3d low =
        after.centre + after.rotation * Eigen::Vector3d(0, 0.9 * after.half.y(), 0);
    const Eigen::Vector3d lowInside = low + 0.5 * after.rotation.col(2);
    const auto hit = tall->bvh.closestHit({lowInside, -after.rotation.col(2)}, 1e-6, 1e30);
    ASSERT_TRUE(hit);
    EXPECT_TRUE(tall->primitives[hit->primitive].emits()) << "seed " << seed;
  }
  EXPECT_GT(checked, 5);
}

// Why the option exists: through the tall window much more of the sunlight lands on walls (and
// the sides of furniture) instead of the floor. Rays from a grid on each sun window's glass.
double sunOnUprightSurfaces(uint32_t firstSeed, uint32_t lastSeed, bool tallWindow) {
  int upright = 0, all = 0;
  for (uint32_t seed = firstSeed; seed <= lastSeed; ++seed) {
    auto scene = generateRoom(seed, 0.2);
    if (!addSunThroughWindow(*scene, seed, tallWindow)) continue;
    const Sun& sun = *scene->sun;
    const Primitive& glass = scene->primitives[scene->lights[sun.window].primitive];
    for (double s = -0.9; s <= 0.9; s += 0.2) {
      for (double t = -0.9; t <= 0.9; t += 0.2) {
        const Eigen::Vector3d from =
            glass.centre +
            glass.rotation * Eigen::Vector3d(s * glass.half.x(), t * glass.half.y(), 0);
        const auto hit = scene->bvh.closestHit({from, sun.direction}, 1e-3, 1e30);
        if (!hit || scene->primitives[hit->primitive].emits()) continue;
        ++all;
        if (std::fabs(hit->normal.y()) < 0.3) ++upright;
      }
    }
  }
  return all > 0 ? static_cast<double>(upright) / all : 0.0;
}

TEST(Sunlight, TallWindowPutsMoreOfTheSunOnTheWalls) {
  const double ordinary = sunOnUprightSurfaces(1, 24, false);
  const double tall = sunOnUprightSurfaces(1, 24, true);
  std::printf("sunlit share on upright surfaces: ordinary %.3f, tall %.3f\n", ordinary, tall);
  EXPECT_GT(tall, ordinary + 0.1);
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
