// rig synth: determinism, image = reflectance * shading, ground-truth sanity, probes.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "tests/synth/synth_fixture.h"

namespace rig::synth {
namespace {

namespace fs = std::filesystem;

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path renderTo(uint32_t seed, const std::string& name) {
  SynthOptions options;
  options.seed = seed;
  options.height = 32;
  options.width = 64;
  options.probes = {Eigen::Vector3d(0.1, 0.05, 0.1)};
  const fs::path dir = fs::temp_directory_path() / ("rig_synth_test_" + name);
  fs::remove_all(dir);
  writeSynthOutput(synthesize(options), options, dir.string());
  return dir;
}

nlohmann::json sceneWithoutTimes(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(readBytes(dir / "scene.json"));
  j.erase("render_seconds");  // wall-clock times are the one thing allowed to differ
  return j;
}

TEST(SynthDeterminism, SameSeedGivesIdenticalFilesAndAnotherSeedAnotherRoom) {
  const fs::path a = renderTo(11, "a"), b = renderTo(11, "b"), c = renderTo(12, "c");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(a)) {
    const std::string name = entry.path().filename().string();
    ASSERT_TRUE(fs::exists(b / name)) << name;
    if (name == "scene.json") continue;
    EXPECT_EQ(readBytes(entry.path()), readBytes(b / name)) << name << " differs";
    ++files;
  }
  EXPECT_GE(files, 11);  // every image of the layout plus the probe
  EXPECT_EQ(sceneWithoutTimes(a), sceneWithoutTimes(b));
  EXPECT_NE(sceneWithoutTimes(a)["room"], sceneWithoutTimes(c)["room"]);
  EXPECT_NE(readBytes(a / "top.exr"), readBytes(c / "top.exr"));
  EXPECT_FALSE(fs::exists(a.string() + ".partial"));
  for (const auto& dir : {a, b, c}) fs::remove_all(dir);
}

TEST(SynthDeterminism, ThreadCountDoesNotChangeTheResult) {
  SynthOptions options;
  options.seed = 21;
  options.height = 32;
  options.width = 64;
  options.threads = 1;
  const SynthResult one = synthesize(options);
  options.threads = 3;
  const SynthResult three = synthesize(options);
  EXPECT_EQ(cv::norm(one.top.radiance, three.top.radiance, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(one.bottom.radiance, three.bottom.radiance, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(one.top.depth, three.top.depth, cv::NORM_INF), 0.0);
}

TEST(SynthConsistency, ImageIsReflectanceTimesShading) {
  const SynthResult& r = testing::sharedScene();
  const Equirect grid = Equirect::of(r.top.radiance);
  // Emitters are excluded: their reflectance is 1 and shading their radiance, so a pixel
  // straddling a lamp's edge averages (1 * L + a * s) / 2, far from the product of averages.
  auto touchesEmitter = [&](int u, int v) {
    for (double du : {-0.5, 0.0, 0.5}) {
      for (double dv : {-0.5, 0.0, 0.5}) {
        const auto hit = r.scene->bvh.closestHit(
            {Eigen::Vector3d::Zero(), grid.direction(u + du, v + dv)}, 1e-6, 1e30);
        if (hit && r.scene->primitives[hit->primitive].emits()) return true;
      }
    }
    return false;
  };
  // Per sample the image is reflectance * shading exactly; per pixel the three are averages
  // over the same 2x2 samples, so they differ by the within-pixel covariance of reflectance and
  // shading, which is zero inside a surface with smooth shading and non-zero only where a pixel
  // straddles an edge or a texture edge inside a shadow boundary.
  double sumError = 0.0, sumImage = 0.0;
  int exactPixels = 0, pixels = 0;
  for (int v = 0; v < r.top.radiance.rows; ++v) {
    for (int u = 0; u < r.top.radiance.cols; ++u) {
      if (touchesEmitter(u, v)) continue;
      ++pixels;
      const cv::Vec3f image = r.top.radiance.at<cv::Vec3f>(v, u);
      const cv::Vec3f a = r.top.reflectance.at<cv::Vec3f>(v, u);
      const cv::Vec3f s = r.top.shading.at<cv::Vec3f>(v, u);
      double pixelError = 0.0, pixelImage = 0.0;
      for (int c = 0; c < 3; ++c) {
        pixelError += std::fabs(image[c] - a[c] * s[c]);
        pixelImage += image[c];
      }
      sumError += pixelError;
      sumImage += pixelImage;
      if (pixelError <= 0.01 * pixelImage) ++exactPixels;
    }
  }
  std::cout << "relative error " << sumError / sumImage
            << ", within 1%: " << 100.0 * exactPixels / pixels << "% of " << pixels << " pixels\n";
  EXPECT_LT(sumError / sumImage, 0.01);
  EXPECT_GT(exactPixels, 0.9 * pixels);
}

TEST(SynthConsistency, OneSamplePerPixelMakesTheProductExact) {
  SynthOptions options;
  options.seed = 3;
  options.height = 32;
  options.width = 64;
  options.supersample = 1;
  const SynthResult r = synthesize(options);
  cv::Mat product = r.top.reflectance.mul(r.top.shading);
  EXPECT_LE(cv::norm(product, r.top.radiance, cv::NORM_INF),
            1e-6 * cv::norm(r.top.radiance, cv::NORM_INF));
}

// (One test per shared scene render: ctest runs every test in its own process.)
TEST(SynthGroundTruth, DepthPositiveNormalsUnitFacingTheCameraFloorAndCeilingAtRoomHeights) {
  const SynthResult& r = testing::sharedScene();
  const Equirect grid = Equirect::of(r.top.depth);
  int bad = 0;
  for (int v = 0; v < grid.height; ++v) {
    for (int u = 0; u < grid.width; ++u) {
      const float depth = r.top.depth.at<float>(v, u);
      ASSERT_GT(depth, 0.f) << "pixel " << u << "," << v;
      ASSERT_LT(depth, 12.f);
      const cv::Vec3f n = r.top.normal.at<cv::Vec3f>(v, u);
      const Eigen::Vector3d normal(n[0], n[1], n[2]);
      EXPECT_NEAR(normal.norm(), 1.0, 1e-5);
      if (normal.dot(grid.direction(u, v)) > 1e-6) ++bad;
    }
  }
  EXPECT_EQ(bad, 0);
  // Straight down from the top camera is the floor (nothing is placed under the rig), straight
  // up the ceiling unless a ceiling light hangs there.
  const int last = r.top.depth.rows - 1;
  const double down = r.top.depth.at<float>(last, 0) * grid.direction(0, last).y();
  EXPECT_LE(down, r.scene->room.floorY + 1e-3);
  EXPECT_GE(down, r.scene->room.floorY - 0.01);  // a rug may lie under the rig
  const double up = r.top.depth.at<float>(0, 0) * grid.direction(0, 0).y();
  EXPECT_LE(up, r.scene->room.ceilingY + 0.05);
  EXPECT_GE(up, r.scene->room.ceilingY - 1e-3);
}

TEST(SynthProbe, ProbeAtTheTopCameraEqualsTheTopImageAndBadProbesAreRefused) {
  const SynthResult& r = testing::sharedScene();
  ASSERT_EQ(r.probes.size(), 1u);
  EXPECT_EQ(r.probes[0].size(), r.top.radiance.size());
  EXPECT_EQ(cv::norm(r.probes[0], r.top.radiance, cv::NORM_INF), 0.0);
  // A point inside a piece of furniture: the centre of the first solid non-shell box.
  Eigen::Vector3d inside = Eigen::Vector3d::Zero();
  for (const Primitive& p : r.scene->primitives) {
    if (p.shape == Shape::Box && p.object > 0 && p.half.minCoeff() > 0.02 && !p.emits()) {
      inside = p.centre;
      break;
    }
  }
  ASSERT_NE(inside, Eigen::Vector3d::Zero());
  SynthOptions options;
  options.seed = 7;
  options.height = 128;
  options.width = 256;
  options.probes = {inside};
  try {
    synthesize(options);
    FAIL() << "probe inside an object was accepted";
  } catch (const rig::Error& e) {
    EXPECT_NE(std::string(e.what()).find("inside an object"), std::string::npos) << e.what();
  }
  options.probes = {Eigen::Vector3d(50, 0, 0)};
  try {
    synthesize(options);
    FAIL() << "probe outside the room was accepted";
  } catch (const rig::Error& e) {
    EXPECT_NE(std::string(e.what()).find("outside the room"), std::string::npos) << e.what();
  }
}

TEST(SynthScene, RoomsVaryInShapeSizeAndLights) {
  int lShapes = 0, boxes = 0;
  double smallest = 1e9, largest = 0;
  for (uint32_t seed = 1; seed <= 24; ++seed) {
    const auto scene = generateRoom(seed, 0.2);
    (scene->room.shape == "L" ? lShapes : boxes)++;
    smallest = std::min(smallest, scene->room.extent.minCoeff());
    largest = std::max(largest, scene->room.extent.maxCoeff());
    const double height = scene->room.floorY - scene->room.ceilingY;
    EXPECT_GE(height, 2.4);
    EXPECT_LE(height, 3.2);
    EXPECT_GE(scene->room.floorY, 1.0);
    EXPECT_LE(scene->room.floorY, 1.6);
    EXPECT_GE(scene->lights.size(), 2u) << "seed " << seed;
    EXPECT_TRUE(scene->room.containsPlan(Eigen::Vector2d::Zero(), 0.6));
    EXPECT_EQ(scene->solidContaining(Eigen::Vector3d::Zero(), 0.0), -1);
  }
  EXPECT_GT(lShapes, 0);
  EXPECT_GT(boxes, 0);
  EXPECT_GE(smallest, 3.0);
  EXPECT_LE(largest, 8.0);
}

}  // namespace
}  // namespace rig::synth
