// rig synth --style: dark and noir (the classic layout repainted, lights reweighted), classroom.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "pipeline/core/error.h"
#include "tools/synth/room_style.h"
#include "tools/synth/synth.h"

namespace rig::synth {
namespace {

// A 32x64 render with one sample per pixel: enough to compare styles' reflectance.
SynthOptions tinyRoom(uint32_t seed) {
  SynthOptions options;
  options.seed = seed;
  options.height = 32;
  options.width = 64;
  options.supersample = 1;
  return options;
}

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
    SynthOptions options = tinyRoom(seed);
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

TEST(RoomStyle, WardrobesStandOnTheFloorUnderTheCeiling) {
  int wardrobes = 0;
  constexpr int kRooms = 10;
  for (uint32_t seed = 1; seed <= kRooms; ++seed) {
    const auto plain = generateRoom(seed, 0.2);
    const auto fitted = generateRoom(seed, 0.2, 4);
    ASSERT_FALSE(std::any_of(plain->objects.begin(), plain->objects.end(),
                             [](const SceneObject& o) { return o.type == "wardrobe"; }));
    for (const SceneObject& object : fitted->objects) {
      if (object.type != "wardrobe") continue;
      ++wardrobes;
      const Room& room = fitted->room;
      EXPECT_NEAR(object.position.y() + object.size.y() / 2, room.floorY, 0.01) << "on the floor";
      EXPECT_GE(object.position.y() - object.size.y() / 2, room.ceilingY - 1e-6) << "under it";
      EXPECT_GE(object.size.y(), 1.9 - 1e-9);
    }
    // Nothing the wardrobes are made of contains the camera.
    EXPECT_LT(fitted->solidContaining(Eigen::Vector3d::Zero(), 0.05), 0) << "seed " << seed;
  }
  EXPECT_GE(wardrobes, 3 * kRooms) << "most of the 4 asked for per room find a free wall";
}

TEST(RoomStyle, NoirRoomsHaveMoreBlackThanDarkOnes) {
  double darkBlack = 0, noirBlack = 0;
  for (uint32_t seed = 10; seed <= 15; ++seed) {
    SynthOptions options = tinyRoom(seed);
    options.style = RoomStyle::Dark;
    const auto blackShare = [](const cv::Mat& reflectance) {
      int black = 0;
      reflectance.forEach<cv::Vec3f>([&](const cv::Vec3f& r, const int*) {
        if (std::max({r[0], r[1], r[2]}) < 0.012f) ++black;  // sRGB < 0.1
      });
      return static_cast<double>(black) / reflectance.total();
    };
    darkBlack += blackShare(synthesize(options).top.reflectance);
    options.style = RoomStyle::Noir;
    const SynthResult noir = synthesize(options);
    noirBlack += blackShare(noir.top.reflectance);
    const auto& objects = noir.scene->objects;
    EXPECT_TRUE(std::any_of(objects.begin(), objects.end(),
                            [](const SceneObject& o) { return o.type == "wardrobe"; }))
        << "seed " << seed;
  }
  EXPECT_GT(noirBlack, 1.5 * darkBlack) << noirBlack / 6 << " vs " << darkBlack / 6;
}

TEST(RoomStyle, ClassroomsHaveRowsOfDesksFacingABoardAndWindowsAlongOneWall) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const auto room = generateClassroom(seed, 0.2);
    int desks = 0, boards = 0, windows = 0, pendants = 0;
    double boardYaw = 0, windowYaw = 0;
    std::vector<double> deskYaws;
    for (const SceneObject& object : room->objects) {
      if (object.type == "school desk") {
        ++desks;
        deskYaws.push_back(object.yawDegrees);
        EXPECT_NEAR(object.position.y() + object.size.y() / 2, room->room.floorY, 0.01);
        EXPECT_TRUE(room->room.containsPlan({object.position.x(), object.position.z()}, 0.2));
      } else if (object.type == "board") {
        ++boards;
        boardYaw = object.yawDegrees;
      } else if (object.type == "window") {
        if (windows++ > 0) {
          EXPECT_NEAR(object.yawDegrees, windowYaw, 1e-6) << "seed " << seed << ": one wall";
        }
        windowYaw = object.yawDegrees;
      }
    }
    for (const Light& light : room->lights) pendants += light.type == "pendant lamp";
    EXPECT_GE(desks, 8) << "seed " << seed;
    EXPECT_EQ(boards, 1) << "seed " << seed;
    EXPECT_GE(windows, 2) << "seed " << seed;
    EXPECT_GE(pendants, 1) << "seed " << seed;
    // The board's frame faces into the room; the desks face it, within their 7 degrees of
    // scatter.
    for (double yaw : deskYaws) {
      const double turn = std::remainder(yaw - boardYaw - 180.0, 360.0);
      EXPECT_LT(std::fabs(turn), 7.0) << "seed " << seed;
    }
    EXPECT_NEAR(std::fabs(std::remainder(windowYaw - boardYaw, 180.0)), 90.0, 1e-6)
        << "the windows are on a wall next to the board's";
    EXPECT_LT(room->solidContaining(Eigen::Vector3d::Zero(), 0.05), 0) << "seed " << seed;
    EXPECT_LT(room->solidContaining(Eigen::Vector3d(0, 0.2, 0), 0.05), 0) << "seed " << seed;
  }
}

TEST(RoomStyle, NamesParseAndAnUnknownStyleIsRefused) {
  EXPECT_EQ(parseRoomStyle("classic"), RoomStyle::Classic);
  EXPECT_EQ(parseRoomStyle("dark"), RoomStyle::Dark);
  EXPECT_EQ(parseRoomStyle("noir"), RoomStyle::Noir);
  EXPECT_EQ(parseRoomStyle("classroom"), RoomStyle::Classroom);
  EXPECT_STREQ(roomStyleName(RoomStyle::Dark), "dark");
  EXPECT_STREQ(roomStyleName(RoomStyle::Noir), "noir");
  EXPECT_STREQ(roomStyleName(RoomStyle::Classroom), "classroom");
  EXPECT_THROW(parseRoomStyle("gloomy"), Error);
}

}  // namespace
}  // namespace rig::synth
