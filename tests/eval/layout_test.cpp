// Tests of `rig eval`'s file discovery, loading, size checks and report on small files on disk.
#include "tools/eval/layout.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/normal_codec.h"
#include "tools/eval/evaluate.h"
#include "tools/eval/report.h"

namespace rig::eval {
namespace {

namespace fs = std::filesystem;

constexpr int kHeight = 32;
constexpr int kWidth = 64;

// A fresh directory per test, removed afterwards.
class EvalLayout : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("rig_eval_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(gt());
    fs::create_directories(pred());
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string gt() const { return (root_ / "gt").string(); }
  std::string pred() const { return (root_ / "pred").string(); }
  std::string in(const std::string& dir, const std::string& name) const {
    return (fs::path(dir) / name).string();
  }

  fs::path root_;
};

cv::Mat depthMap(float scale = 1.f, int height = kHeight) {
  cv::Mat depth(height, 2 * height, CV_32FC1);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) depth.at<float>(v, u) = scale * (1.f + 0.05f * (u + v));
  return depth;
}

cv::Mat normalMap() {
  std::mt19937 rng(1);
  std::normal_distribution<float> normal;
  cv::Mat normals(kHeight, kWidth, CV_32FC3);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u)
      normals.at<cv::Vec3f>(v, u) = cv::normalize(cv::Vec3f(normal(rng), normal(rng), normal(rng)));
  return normals;
}

// Even codes, so that half of them is exact in 8 bits.
cv::Mat reflectancePng() {
  std::mt19937 rng(2);
  std::uniform_int_distribution<int> code(0, 127);
  cv::Mat image(kHeight, kWidth, CV_8UC3);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u)
      for (int c = 0; c < 3; ++c) image.at<cv::Vec3b>(v, u)[c] = static_cast<uchar>(2 * code(rng));
  return image;
}

cv::Mat radianceMap(float level) {
  cv::Mat map(kHeight, kWidth, CV_32FC3);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u)
      map.at<cv::Vec3f>(v, u) = cv::Vec3f(level * (1 + u), level * (1 + v), level);
  return map;
}

// light_i and probe_i are compared only where both records put them at the same point: a map
// taken elsewhere (rig process chose its own points) is listed as not evaluated, not scored.
TEST_F(EvalLayout, LightsPairOnlyWhereTheyWereTakenAtTheSamePoint) {
  writeExr(in(gt(), "probe_0.exr"), radianceMap(1.f));
  writeExr(in(gt(), "probe_1.exr"), radianceMap(1.f));
  writeExr(in(pred(), "light_0.exr"), radianceMap(1.f));
  writeExr(in(pred(), "light_1.exr"), radianceMap(1.f));
  std::ofstream(in(gt(), "scene.json")) << R"({"probes": [
      {"file": "probe_0.exr", "position": [0, 0, 1]},
      {"file": "probe_1.exr", "position": [1, 0, 0]}]})";
  std::ofstream(in(pred(), "manifest.json")) << R"({"probes": [
      {"map": "light_0.exr", "point": [0.004, 0, 1.003]},
      {"map": "light_1.exr", "point": [0.05, 0.05, 2.08]}]})";
  EvalSources sources;
  sources.gtDir = gt();
  sources.predDir = pred();
  const EvalFiles files = discoverFiles(sources);
  ASSERT_EQ(files.lights.size(), 1u);
  EXPECT_EQ(files.lights[0].name, "light_0");
  // (The other lines are the depth, normals and reflectance this folder does not have.)
  const auto light1 =
      std::find_if(files.missing.begin(), files.missing.end(),
                   [](const std::string& line) { return line.rfind("light_1", 0) == 0; });
  ASSERT_NE(light1, files.missing.end());
  EXPECT_NE(light1->find("light_1: taken at (0.050, 0.050, 2.080), probe_1 at "
                         "(1.000, 0.000, 0.000): not the same point"),
            std::string::npos)
      << *light1;
}

TEST_F(EvalLayout, SynthGroundTruthAgainstOurPredictions) {
  writeExr(in(gt(), "depth.exr"), depthMap());
  writeExr(in(gt(), "normal.exr"), normalMap());
  writePng(in(gt(), "reflectance.png"), reflectancePng());
  writeExr(in(gt(), "probe_0.exr"), radianceMap(1.f));
  writeExr(in(gt(), "probe_1.exr"), radianceMap(1.f));
  writeExr(in(pred(), "depth.exr"), depthMap(1.1f));
  writePng(in(pred(), "normal.png"), encodeNormalPng(normalMap()));
  writePng(in(pred(), "reflectance.png"), reflectancePng() / 2);
  writePng(in(pred(), "reflectance_refined.png"), reflectancePng());
  writeExr(in(pred(), "light_0.exr"), radianceMap(4.f));

  EvalSources sources;
  sources.gtDir = gt();
  sources.predDir = pred();
  const EvalFiles files = discoverFiles(sources);
  ASSERT_TRUE(files.depth && files.normal);
  EXPECT_EQ(files.depth->pred, in(pred(), "depth.exr"));
  EXPECT_EQ(files.depth->gt, in(gt(), "depth.exr"));
  EXPECT_EQ(files.normal->pred, in(pred(), "normal.png"));
  EXPECT_EQ(files.normal->gt, in(gt(), "normal.exr"));
  ASSERT_EQ(files.reflectance.size(), 2u);
  EXPECT_EQ(files.reflectance[0].name, "refined");
  EXPECT_EQ(files.reflectance[1].name, "coarse");
  EXPECT_EQ(files.reflectance[1].files.pred, in(pred(), "reflectance.png"));
  ASSERT_EQ(files.lights.size(), 1u);
  EXPECT_EQ(files.lights[0].files.gt, in(gt(), "probe_0.exr"));
  ASSERT_EQ(files.missing.size(), 1u);  // probe_1 has no light_1
  EXPECT_NE(files.missing[0].find("light_1.exr"), std::string::npos);

  const EvalReport report = evaluate(files);
  ASSERT_TRUE(report.depth && report.normalMae);
  EXPECT_NEAR(report.depth->full.absRel, 0.1, 1e-6);
  EXPECT_DOUBLE_EQ(report.depth->mid.delta1, 1.0);
  // 8-bit PNG quantisation of the normals costs well under a degree, but not nothing.
  EXPECT_GT(report.normalMae->full, 0.01);
  EXPECT_LT(report.normalMae->full, 0.5);
  EXPECT_NEAR(report.reflectance[0].smse.full, 0.0, 1e-12);
  EXPECT_NEAR(report.reflectance[1].smse.mid, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(report.lights[0].psnrDb, kPsnrCapDb);

  const std::string table = formatReport(report);
  EXPECT_NE(table.find("normal MAE (degrees)"), std::string::npos);
  EXPECT_NE(table.find("depth valid share"), std::string::npos);
  EXPECT_NE(table.find("illumination PSNR (dB), light_0"), std::string::npos);

  const std::string jsonPath = in(pred(), "scores.json");
  writeReportJson(jsonPath, report);
  std::ifstream jsonFile(jsonPath);
  const nlohmann::json json = nlohmann::json::parse(jsonFile);
  EXPECT_NEAR(json["depth"]["full"]["abs_rel"].get<double>(), 0.1, 1e-6);
  EXPECT_DOUBLE_EQ(json["normal"]["mae_deg"]["mid"].get<double>(), report.normalMae->mid);
  EXPECT_EQ(json["reflectance"]["coarse"]["pred"], in(pred(), "reflectance.png"));
  EXPECT_DOUBLE_EQ(json["illumination"]["light_0"]["psnr_db"].get<double>(), kPsnrCapDb);
  EXPECT_EQ(json["missing"].size(), 1u);
}

TEST_F(EvalLayout, Lrg360GroundTruthAgainstPaperOutputs) {
  writeExr(in(gt(), "depth_gt.exr"), depthMap());
  writePng(in(gt(), "normal_gt.png"), encodeNormalPng(normalMap()));
  // The paper's albedo_gt.png is RGBA: the alpha channel must not take part in the score.
  cv::Mat bgra;
  cv::cvtColor(reflectancePng(), bgra, cv::COLOR_RGB2BGRA);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) bgra.at<cv::Vec4b>(v, u)[3] = static_cast<uchar>(u * 4);
  ASSERT_TRUE(cv::imwrite(in(gt(), "albedo_gt.png"), bgra));
  writePng(in(gt(), "output_normal.png"), encodeNormalPng(normalMap()));
  writePng(in(gt(), "output_albedo_refined.png"), reflectancePng());
  writePng(in(gt(), "output_albedo_coarse.png"), reflectancePng() / 2);

  // The lrg360 folder is both the ground truth and the prediction.
  EvalSources sources;
  sources.gtDir = gt();
  sources.predDir = gt();
  const EvalFiles files = discoverFiles(sources);
  EXPECT_FALSE(files.depth);  // the paper publishes no depth
  ASSERT_EQ(files.missing.size(), 1u);
  EXPECT_NE(files.missing[0].find("depth: no prediction"), std::string::npos);
  ASSERT_TRUE(files.normal);
  EXPECT_EQ(files.normal->pred, in(gt(), "output_normal.png"));
  EXPECT_EQ(files.normal->gt, in(gt(), "normal_gt.png"));
  ASSERT_EQ(files.reflectance.size(), 2u);
  EXPECT_EQ(files.reflectance[0].files.pred, in(gt(), "output_albedo_refined.png"));
  EXPECT_EQ(files.reflectance[1].files.pred, in(gt(), "output_albedo_coarse.png"));
  EXPECT_EQ(files.reflectance[0].files.gt, in(gt(), "albedo_gt.png"));

  const EvalReport report = evaluate(files);
  EXPECT_NEAR(report.normalMae->full, 0.0, 1e-3);  // same PNG codes on both sides
  EXPECT_NEAR(report.reflectance[0].smse.full, 0.0, 1e-12);
  EXPECT_NEAR(report.reflectance[1].smse.full, 0.0, 1e-12);
}

TEST_F(EvalLayout, ExplicitFilesReplaceDiscovery) {
  writeExr(in(gt(), "depth.exr"), depthMap());
  writeExr(in(pred(), "depth.exr"), depthMap(1.1f));
  writeExr(in(root_.string(), "mine.exr"), depthMap(1.2f));
  writeExr(in(root_.string(), "light.exr"), radianceMap(2.f));
  writeExr(in(root_.string(), "probe.exr"), radianceMap(1.f));
  EvalSources sources;
  sources.gtDir = gt();
  sources.predDir = pred();
  sources.depth = in(root_.string(), "mine.exr");
  sources.light = in(root_.string(), "light.exr");
  sources.lightGt = in(root_.string(), "probe.exr");
  const EvalReport report = evaluate(discoverFiles(sources));
  ASSERT_TRUE(report.depth);
  EXPECT_NEAR(report.depth->full.absRel, 0.2, 1e-6);
  ASSERT_EQ(report.lights.size(), 1u);
  EXPECT_DOUBLE_EQ(report.lights[0].psnrDb, kPsnrCapDb);

  // A light without its ground truth is refused, as is an explicit file that does not exist.
  sources.lightGt.clear();
  EXPECT_THROW(discoverFiles(sources), Error);
  sources.light.clear();
  sources.depth = in(root_.string(), "absent.exr");
  try {
    discoverFiles(sources);
    FAIL() << "a missing explicit file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.exr"), std::string::npos) << e.what();
  }
}

TEST_F(EvalLayout, SizeMismatchNamesBothFilesAndSizes) {
  writeExr(in(gt(), "depth.exr"), depthMap());
  writeExr(in(pred(), "depth.exr"), depthMap(1.f, kHeight / 2));
  EvalSources sources;
  sources.gtDir = gt();
  sources.predDir = pred();
  try {
    evaluate(discoverFiles(sources));
    FAIL() << "a prediction of another size was accepted";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(in(pred(), "depth.exr")), std::string::npos) << message;
    EXPECT_NE(message.find(in(gt(), "depth.exr")), std::string::npos) << message;
    EXPECT_NE(message.find("32x16"), std::string::npos) << message;
    EXPECT_NE(message.find("64x32"), std::string::npos) << message;
  }
}

TEST_F(EvalLayout, RefusesNon2To1ImagesWrongChannelsAndEmptyFolders) {
  EvalSources sources;
  sources.gtDir = gt();
  sources.predDir = pred();
  EXPECT_THROW(discoverFiles(sources), Error);  // nothing to evaluate
  sources.gtDir = in(root_.string(), "no_such_dir");
  EXPECT_THROW(discoverFiles(sources), Error);

  writeExr(in(gt(), "square.exr"), cv::Mat(kHeight, kHeight, CV_32FC1, cv::Scalar(1)));
  try {
    loadDepthMap(in(gt(), "square.exr"));
    FAIL() << "a square depth map was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("square.exr"), std::string::npos) << e.what();
  }
  writeExr(in(gt(), "rgb.exr"), radianceMap(1.f));
  EXPECT_THROW(loadDepthMap(in(gt(), "rgb.exr")), Error);
  writeExr(in(gt(), "grey.exr"), depthMap());
  EXPECT_THROW(loadNormalMap(in(gt(), "grey.exr")), Error);
  EXPECT_THROW(loadIlluminationMap(in(gt(), "grey.exr")), Error);
}

}  // namespace
}  // namespace rig::eval
