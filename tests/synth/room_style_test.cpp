// rig synth --style dark: same layout as the classic room, darker materials, reweighted lights.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "pipeline/core/error.h"
#include "tools/synth/room_style.h"
#include "tools/synth/synth.h"

namespace rig::synth {
namespace {

TEST(RoomStyle, DarkKeepsTheLayoutAndRepaintsWithDarkMaterials) {
  int nearBlack = 0, furnitureMaterials = 0, darkerFloors = 0;
  constexpr int kRooms = 12;
  for (uint32_t seed = 1; seed <= kRooms; ++seed) {
    const auto classic = generateRoom(seed, 0.2);
    auto dark = generateRoom(seed, 0.2);
    applyDarkInteriorStyle(*dark, seed);
    ASSERT_EQ(dark->primitives.size(), classic->primitives.size());
    ASSERT_EQ(dark->materials.size(), classic->materials.size());
    ASSERT_EQ(dark->lights.size(), classic->lights.size());
    for (size_t i = 0; i < dark->primitives.size(); ++i) {
      EXPECT_EQ(dark->primitives[i].centre, classic->primitives[i].centre);
      EXPECT_EQ(dark->primitives[i].material, classic->primitives[i].material);
    }
    for (const Light& light : dark->lights) {
      const double ratio = dark->primitives[light.primitive].emission.sum() /
                           classic->primitives[light.primitive].emission.sum();
      EXPECT_GE(ratio, 0.25 - 1e-6);
      EXPECT_LE(ratio, 2.0 + 1e-6);
    }
    if (dark->materials[1].base.mean() < classic->materials[1].base.mean()) ++darkerFloors;
    EXPECT_EQ(dark->materials[2].base, classic->materials[2].base) << "ceiling stays light";
    for (size_t i = 3; i < dark->materials.size(); ++i) {
      if (dark->materials[i].name == "light housing") continue;
      ++furnitureMaterials;
      if (dark->materials[i].base.maxCoeff() < 0.05) ++nearBlack;
      EXPECT_LE(dark->materials[i].base.mean(), classic->materials[i].base.mean() + 1e-9)
          << "seed " << seed << " material " << i << " " << dark->materials[i].name;
    }
  }
  EXPECT_GE(darkerFloors, kRooms / 2);
  EXPECT_GT(nearBlack, furnitureMaterials / 5) << nearBlack << " of " << furnitureMaterials;
  EXPECT_LT(nearBlack, furnitureMaterials * 7 / 10) << nearBlack << " of " << furnitureMaterials;
}

TEST(RoomStyle, DarkRoomsRenderDarkerReflectanceAndSayTheirStyle) {
  double classicMean = 0, darkMean = 0;
  for (uint32_t seed = 3; seed <= 6; ++seed) {
    SynthOptions options;
    options.seed = seed;
    options.height = 32;
    options.width = 64;
    options.supersample = 1;
    classicMean += cv::mean(synthesize(options).top.reflectance)[1];
    options.style = RoomStyle::Dark;
    const SynthResult dark = synthesize(options);
    darkMean += cv::mean(dark.top.reflectance)[1];
    // image = reflectance * shading still holds per sample.
    cv::Mat product = dark.top.reflectance.mul(dark.top.shading);
    EXPECT_LT(cv::norm(product, dark.top.radiance, cv::NORM_INF),
              1e-3 * (1 + cv::norm(dark.top.radiance, cv::NORM_INF)));
  }
  EXPECT_LT(darkMean, 0.85 * classicMean) << darkMean / 4 << " vs " << classicMean / 4;
}

TEST(RoomStyle, NamesParseAndAnUnknownStyleIsRefused) {
  EXPECT_EQ(parseRoomStyle("classic"), RoomStyle::Classic);
  EXPECT_EQ(parseRoomStyle("dark"), RoomStyle::Dark);
  EXPECT_STREQ(roomStyleName(RoomStyle::Dark), "dark");
  EXPECT_THROW(parseRoomStyle("gloomy"), Error);
}

}  // namespace
}  // namespace rig::synth
