// rig synth --dark-floor: dark planks in the truth, and under --specular a sheen that makes the
// floor look lighter than its albedo (what lrg360's bedroom floor does).
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/core.hpp>

#include "tools/synth/dark_floor.h"
#include "tools/synth/synth.h"

namespace rig::synth {
namespace {

double luminance(const Eigen::Vector3d& c) {
  return 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z();
}

TEST(DarkFloor, DarkVarnishedPlanksOnlyOnTheFloor) {
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    auto scene = generateRoom(seed, 0.2);
    const auto before = scene->materials;
    applyDarkFloor(*scene, seed, false);
    const Material& floor = scene->materials[1];
    EXPECT_EQ(floor.pattern, Pattern::Planks);
    EXPECT_GE(luminance(floor.base), 0.0099) << "seed " << seed;
    EXPECT_LE(luminance(floor.base), 0.0501) << "seed " << seed;
    EXPECT_LT(luminance(floor.accent), luminance(floor.base));
    EXPECT_EQ(floor.specular, 0.0) << "matte without --specular";
    for (size_t i = 0; i < before.size(); ++i) {
      if (i == 1) continue;
      EXPECT_EQ(scene->materials[i].base, before[i].base) << "material " << i << " untouched";
    }
    applyDarkFloor(*scene, seed, true);
    EXPECT_GE(scene->materials[1].specular, 0.04);
    EXPECT_GE(scene->materials[1].gloss, 0.5);
  }
}

// Mean luminance of a CV_32FC3 layer over the pixels facing up (true normal, y down: the floor
// and table tops).
double floorMean(const cv::Mat& layer, const cv::Mat& normal) {
  double sum = 0;
  int count = 0;
  for (int v = 0; v < layer.rows; ++v)
    for (int u = 0; u < layer.cols; ++u) {
      if (normal.at<cv::Vec3f>(v, u)[1] > -0.95f) continue;
      const cv::Vec3f p = layer.at<cv::Vec3f>(v, u);
      sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];  // linear RGB
      ++count;
    }
  return count ? sum / count : 0;
}

TEST(DarkFloor, TheSheenLightsTheFloorBeyondItsDiffuseShare) {
  SynthOptions options;
  options.seed = 9004;  // a classic room: its own floor is light wood
  options.width = 128;
  options.height = 64;
  options.supersample = 1;
  options.specular = true;
  const SynthResult plain = synthesize(options);
  options.darkFloor = true;
  const SynthResult dark = synthesize(options);
  const double plainAlbedo = floorMean(plain.top.reflectance, plain.top.normal);
  const double darkAlbedo = floorMean(dark.top.reflectance, dark.top.normal);
  EXPECT_LT(darkAlbedo, 0.6 * plainAlbedo) << "the truth is darker";
  // Radiance over (albedo x diffuse shading): the reflection's share of what the camera sees.
  const cv::Mat diffuse = dark.top.reflectance.mul(dark.top.shading);
  const double seen = floorMean(dark.top.radiance, dark.top.normal);
  const double diffuseSeen = floorMean(diffuse, dark.top.normal);
  std::printf("floor albedo %.4f -> %.4f; seen %.4f against a diffuse %.4f\n", plainAlbedo,
              darkAlbedo, seen, diffuseSeen);
  EXPECT_GT(seen, 1.3 * diffuseSeen) << "the varnish adds at least 30 % to the dark floor";
}

}  // namespace
}  // namespace rig::synth
