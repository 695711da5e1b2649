// rig synth --specular: clear-coat reflections on top of unchanged ground-truth layers.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "tools/synth/specular_finish.h"
#include "tools/synth/synth.h"

namespace rig::synth {
namespace {

SynthOptions smallRoom(uint32_t seed, bool specular) {
  SynthOptions options;
  options.seed = seed;
  options.style = RoomStyle::Dark;
  options.height = 48;
  options.width = 96;
  options.supersample = 1;  // one sample a pixel: the matte radiance is exactly R x S
  options.exposure = 1.0;   // the same exposure with and without, so radiances compare
  options.specular = specular;
  return options;
}

TEST(SpecularFinish, FresnelRisesFromF0AtNormalIncidenceToOneAtGrazing) {
  EXPECT_NEAR(schlickFresnel(0.04, 1.0), 0.04, 1e-12);
  EXPECT_NEAR(schlickFresnel(0.04, 0.0), 1.0, 1e-12);
  EXPECT_GT(schlickFresnel(0.04, 0.2), schlickFresnel(0.04, 0.6));
}

TEST(SpecularFinish, EveryMaterialGetsAFinishAndFloorsMayBeGlossy) {
  int glossyFurniture = 0, furniture = 0, glossyFloors = 0;
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    auto scene = generateRoom(seed, 0.2);
    const auto before = generateRoom(seed, 0.2);
    applySpecularFinish(*scene, seed);
    for (size_t i = 0; i < scene->materials.size(); ++i) {
      const Material& m = scene->materials[i];
      EXPECT_EQ(m.base, before->materials[i].base) << "albedo unchanged";
      EXPECT_GE(m.specular, 0.01);
      EXPECT_LE(m.specular, 0.05);
      EXPECT_GE(m.gloss, 0.0);
      EXPECT_LE(m.gloss, 0.9);
      if (i == 0 || i == 2) {
        EXPECT_EQ(m.gloss, 0.0) << "walls and ceiling are matte";
      }
      if (i == 1 && m.gloss > 0.0) ++glossyFloors;
      if (i >= 3) {
        ++furniture;
        if (m.gloss >= 0.3) ++glossyFurniture;
      }
    }
  }
  EXPECT_GE(glossyFloors, 5);
  EXPECT_GT(glossyFurniture, furniture / 5);
  EXPECT_LT(glossyFurniture, furniture * 4 / 5);
}

TEST(SpecularFinish, RadianceGainsAReflectionWhileTheGroundTruthLayersStay) {
  for (uint32_t seed : {3u, 7u}) {
    const SynthResult matte = synthesize(smallRoom(seed, false));
    const SynthResult shiny = synthesize(smallRoom(seed, true));
    EXPECT_EQ(cv::norm(matte.top.reflectance, shiny.top.reflectance, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(matte.top.shading, shiny.top.shading, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(matte.top.depth, shiny.top.depth, cv::NORM_INF), 0.0);
    // The matte render is reflectance x shading; the specular one adds light, never removes it.
    cv::Mat product = matte.top.reflectance.mul(matte.top.shading);
    EXPECT_LT(cv::norm(product, matte.top.radiance, cv::NORM_INF), 1e-4);
    cv::Mat added = shiny.top.radiance - matte.top.radiance;
    double lowest = 0;
    cv::minMaxLoc(added.reshape(1), &lowest);
    EXPECT_GE(lowest, -1e-6);
    // Black surfaces (albedo < 0.03) now show about the dielectric's few percent of the light
    // around them: the grey sheen of black lacquer rather than black.
    double matteSum = 0, shinySum = 0, shadingSum = 0;
    int black = 0;
    for (int v = 0; v < matte.top.radiance.rows; ++v) {
      for (int u = 0; u < matte.top.radiance.cols; ++u) {
        const cv::Vec3f r = matte.top.reflectance.at<cv::Vec3f>(v, u);
        if (std::max({r[0], r[1], r[2]}) >= 0.03f) continue;
        ++black;
        matteSum += cv::sum(matte.top.radiance.at<cv::Vec3f>(v, u))[0];
        shinySum += cv::sum(shiny.top.radiance.at<cv::Vec3f>(v, u))[0];
        shadingSum += cv::sum(matte.top.shading.at<cv::Vec3f>(v, u))[0];
      }
    }
    ASSERT_GT(black, 20) << "seed " << seed;
    EXPECT_GT(shinySum - matteSum, 0.01 * shadingSum) << "seed " << seed;
    EXPECT_LT(shinySum - matteSum, 0.5 * shadingSum) << "seed " << seed;
  }
}

}  // namespace
}  // namespace rig::synth
