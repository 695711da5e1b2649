// The acceptance check of the int8 engine on trained weights: on the lrg360 synthetic
// scenes (ground-truth depth as input), int8 normal MAE within 1 degree of float and int8
// reflectance sMSE within 5 % (relative) of float, full and mid. Skips until a trained model
// is shipped at models/rnnet/rnnet.rnnet (float; models/rnnet/rnnet_int8.rnnet is used if
// present, else the float model is quantized here, calibrated on both scenes).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/color.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/normal_codec.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/quantize.h"
#include "tools/eval/metrics.h"

namespace rig::rnnet {
namespace {

namespace fs = std::filesystem;

struct Scene {
  std::string name;
  cv::Mat rgb, depth, normalGt, albedoGt;
};

const fs::path kModelDir = fs::path(RIG_RNNET_MODEL_DIR);

std::vector<Scene> loadScenes(bool linearInput) {
  std::vector<Scene> scenes;
  for (const char* name : {"bedroom", "classroom"}) {
    const fs::path dir = fs::path(RIG_SHARED_DATA_DIR) / "lrg360" / "synthetic" / name;
    if (!fs::exists(dir / "up.png")) continue;
    Scene s;
    s.name = name;
    if (linearInput) {
      s.rgb = readLinearRgb((dir / "up.png").string());
    } else {
      readPng((dir / "up.png").string()).convertTo(s.rgb, CV_32FC3, 1.0 / 255);
    }
    s.depth = readExr((dir / "depth_gt.exr").string());
    s.normalGt = decodeNormalPng(readPng((dir / "normal_gt.png").string()));
    s.albedoGt = readPng((dir / "albedo_gt.png").string());
    scenes.push_back(std::move(s));
  }
  return scenes;
}

TEST(RnnetQuality, Int8MatchesFloatOnTrainedWeights) {
  const fs::path floatPath = kModelDir / "rnnet.rnnet";
  if (!fs::exists(floatPath)) GTEST_SKIP() << "no trained model at " << floatPath << " yet";
  const Model floatModel = Model::load(floatPath.string());
  const auto config = nlohmann::json::parse(floatModel.graph().configJson);
  const bool linearInput = config.value("input_color", std::string("linear")) == "linear";
  const std::vector<Scene> scenes = loadScenes(linearInput);
  if (scenes.empty())
    GTEST_SKIP() << "lrg360 synthetic scenes not found under " << RIG_SHARED_DATA_DIR;

  std::unique_ptr<Model> int8Model;
  if (fs::exists(kModelDir / "rnnet_int8.rnnet")) {
    int8Model = std::make_unique<Model>(Model::load((kModelDir / "rnnet_int8.rnnet").string()));
  } else {
    std::vector<Tensor> calibration;
    for (const Scene& s : scenes) calibration.push_back(makeInputTensor(s.rgb, s.depth));
    int8Model =
        std::make_unique<Model>(Model::fromGraph(quantizeGraph(floatModel, calibration, 2)));
  }
  RunOptions options;
  options.threads = 2;
  for (const Scene& s : scenes) {
    const Prediction f = floatModel.run(s.rgb, s.depth, options);
    const Prediction q = int8Model->run(s.rgb, s.depth, options);
    for (eval::Region region : {eval::Region::Full, eval::Region::Mid}) {
      const char* regionName = region == eval::Region::Full ? "full" : "mid";
      const double maeFloat = eval::normalMaeDegrees(f.normal, s.normalGt, region);
      const double maeInt8 = eval::normalMaeDegrees(q.normal, s.normalGt, region);
      const double smseFloat =
          eval::reflectanceSmse(linearToSrgb8(f.reflectance), s.albedoGt, region);
      const double smseInt8 =
          eval::reflectanceSmse(linearToSrgb8(q.reflectance), s.albedoGt, region);
      std::printf("%s %s: normal MAE float %.2f int8 %.2f deg; sMSE float %.4f int8 %.4f\n",
                  s.name.c_str(), regionName, maeFloat, maeInt8, smseFloat, smseInt8);
      EXPECT_LE(std::fabs(maeInt8 - maeFloat), 1.0) << s.name << " " << regionName;
      EXPECT_LE(std::fabs(smseInt8 - smseFloat), 0.05 * smseFloat) << s.name << " " << regionName;
    }
  }
}

}  // namespace
}  // namespace rig::rnnet
