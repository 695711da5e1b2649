// The shipped RN-Net models on the lrg360 synthetic scenes (ground-truth depth as input): int8
// within 1 degree normal MAE and 5 % relative reflectance sMSE of float (issue 4), and the float
// model better than the paper's published normals and than the colour image as reflectance.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "pipeline/core/image_io.h"
#include "pipeline/core/normal_codec.h"
#include "pipeline/rnnet/depth_normals.h"
#include "pipeline/rnnet/model.h"
#include "tools/eval/metrics.h"

namespace rig::rnnet {
namespace {

namespace fs = std::filesystem;

const fs::path kModels(RIG_MODELS_DIR);

struct Scene {
  std::string name;
  double paperNormalMaeFull;  // lrg360 README, scores of the paper's published results
  cv::Mat rgb, depth, normalGt, albedoGt;
};

struct Scores {
  double maeFull, maeMid, smseFull, smseMid;
};

Scores score(const Model& model, const Scene& s) {
  RunOptions options;
  options.threads = 2;
  auto [reflectance, normal] =
      model.runTensor(makeNetworkInput(s.rgb, s.depth, model.graph().inputChannels), options);
  const cv::Mat n(normal.height, normal.width, CV_32FC3, normal.f.data());
  const cv::Mat r(reflectance.height, reflectance.width, CV_32FC3, reflectance.f.data());
  cv::Mat r8;
  r.convertTo(r8, CV_8UC3, 255.0);  // the shipped nets predict sRGB, as `rig rnnet` writes it
  return {eval::normalMaeDegrees(n, s.normalGt, eval::Region::Full),
          eval::normalMaeDegrees(n, s.normalGt, eval::Region::Mid),
          eval::reflectanceSmse(r8, s.albedoGt, eval::Region::Full),
          eval::reflectanceSmse(r8, s.albedoGt, eval::Region::Mid)};
}

TEST(ShippedRnnet, Int8MatchesFloatAndBeatsBaselinesOnLrg360) {
  const fs::path floatPath = kModels / RIG_SHIPPED_FLOAT_MODEL,
                 int8Path = kModels / RIG_SHIPPED_INT8_MODEL;
  if (!fs::exists(floatPath) || !fs::exists(int8Path))
    GTEST_SKIP() << "no shipped models in " << kModels;
  std::vector<Scene> scenes;
  for (auto [name, paper] : {std::pair{"bedroom", 12.7}, std::pair{"classroom", 14.2}}) {
    const fs::path dir = fs::path(RIG_SHARED_DATA_DIR) / "lrg360" / "synthetic" / name;
    if (!fs::exists(dir / "up.png")) continue;
    Scene s{name, paper, {}, {}, {}, {}};
    readPng((dir / "up.png").string()).convertTo(s.rgb, CV_32FC3, 1.0 / 255);
    s.depth = readExr((dir / "depth_gt.exr").string());
    s.normalGt = decodeNormalPng(readPng((dir / "normal_gt.png").string()));
    s.albedoGt = readPng((dir / "albedo_gt.png").string());
    scenes.push_back(std::move(s));
  }
  if (scenes.empty())
    GTEST_SKIP() << "lrg360 synthetic scenes not found under " << RIG_SHARED_DATA_DIR;
  const Model floatModel = Model::load(floatPath.string());
  const Model int8Model = Model::load(int8Path.string());
  ASSERT_FALSE(floatModel.isInt8());
  ASSERT_TRUE(int8Model.isInt8());
  for (const Scene& s : scenes) {
    const Scores f = score(floatModel, s), q = score(int8Model, s);
    cv::Mat image8;
    s.rgb.convertTo(image8, CV_8UC3, 255.0);
    const double imageSmse = eval::reflectanceSmse(image8, s.albedoGt, eval::Region::Full);
    std::printf(
        "%s: normal MAE full/mid float %.2f/%.2f int8 %.2f/%.2f deg; sMSE full/mid float "
        "%.4f/%.4f int8 %.4f/%.4f (colour image as reflectance %.4f)\n",
        s.name.c_str(), f.maeFull, f.maeMid, q.maeFull, q.maeMid, f.smseFull, f.smseMid, q.smseFull,
        q.smseMid, imageSmse);
    EXPECT_LE(std::fabs(q.maeFull - f.maeFull), 1.0) << s.name;
    EXPECT_LE(std::fabs(q.maeMid - f.maeMid), 1.0) << s.name;
    EXPECT_LE(std::fabs(q.smseFull - f.smseFull), 0.05 * f.smseFull) << s.name;
    EXPECT_LE(std::fabs(q.smseMid - f.smseMid), 0.05 * f.smseMid) << s.name;
    EXPECT_LT(f.maeFull, s.paperNormalMaeFull) << s.name;
    EXPECT_LT(f.smseFull, imageSmse) << s.name;
  }
}

}  // namespace
}  // namespace rig::rnnet
