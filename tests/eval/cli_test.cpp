// Tests of the `rig eval` command line: help, exit codes, one-line errors, the JSON file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pipeline/core/image_io.h"
#include "tests/support/rig_cli.h"

namespace {

namespace fs = std::filesystem;

using rig::testing::RigRun;
using rig::testing::runRig;
const std::string kRig = rig::testing::rigBinary();

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kRig)) GTEST_SKIP() << kRig << " is not built";
    root_ = fs::temp_directory_path() /
            ("rig_eval_cli_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "gt");
    fs::create_directories(root_ / "pred");
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string path(const std::string& name) const { return (root_ / name).string(); }
  fs::path root_;
};

cv::Mat depth(int height, float scale) {
  cv::Mat map(height, 2 * height, CV_32FC1);
  for (int v = 0; v < map.rows; ++v)
    for (int u = 0; u < map.cols; ++u) map.at<float>(v, u) = scale * (1.f + 0.01f * (u + v));
  return map;
}

TEST_F(EvalCli, HelpNamesEveryOption) {
  const RigRun run = runRig("eval --help");
  EXPECT_EQ(run.exitCode, 0);
  for (const char* option :
       {"--gt", "--pred", "--json", "--depth ", "--normal ", "--reflectance ", "--light ",
        "--depth-gt", "--normal-gt", "--reflectance-gt", "--light-gt", "--help"}) {
    EXPECT_NE(run.output.find(option), std::string::npos) << option << " missing from\n"
                                                          << run.output;
  }
}

TEST_F(EvalCli, BadCommandLinesExitTwoWithOneLine) {
  for (const std::string arguments :
       {"eval", "eval --bogus", "eval --gt", "eval --gt . --light a.exr"}) {
    const RigRun run = runRig(arguments);
    EXPECT_EQ(run.exitCode, 2) << arguments << ": " << run.output;
    EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
  }
}

TEST_F(EvalCli, ScoresDepthAndWritesJson) {
  rig::writeExr(path("gt/depth.exr"), depth(16, 1.f));
  rig::writeExr(path("pred/depth.exr"), depth(16, 1.1f));
  const RigRun run = runRig("eval --gt " + path("gt") + " --pred " + path("pred") + " --json " +
                            path("scores.json"));
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_NE(run.output.find("depth AbsRel"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("0.1000"), std::string::npos) << run.output;
  std::ifstream file(path("scores.json"));
  const nlohmann::json json = nlohmann::json::parse(file);
  EXPECT_NEAR(json["depth"]["mid"]["abs_rel"].get<double>(), 0.1, 1e-6);
}

// With the true normals beside the reflectance, the JSON splits each reflectance sMSE by
// surface; the parts add up to the whole.
TEST_F(EvalCli, SplitsReflectanceErrorBySurfaceWhenTheTruthHasNormals) {
  cv::Mat truth(16, 32, CV_8UC3), normals(16, 32, CV_32FC3);
  for (int v = 0; v < 16; ++v)
    for (int u = 0; u < 32; ++u) {
      const bool floor = v >= 12;
      truth.at<cv::Vec3b>(v, u) = floor ? cv::Vec3b(60, 50, 40) : cv::Vec3b(200, 190, 180);
      normals.at<cv::Vec3f>(v, u) = floor ? cv::Vec3f(0, -1, 0) : cv::Vec3f(0, 0, -1);
    }
  cv::Mat prediction = truth.clone();
  prediction.rowRange(12, 16) += cv::Scalar::all(60);
  rig::writePng(path("gt/reflectance.png"), truth);
  rig::writeExr(path("gt/normal.exr"), normals);
  rig::writePng(path("pred/reflectance_refined.png"), prediction);
  const RigRun run = runRig("eval --gt " + path("gt") + " --pred " + path("pred") + " --json " +
                            path("scores.json"));
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_NE(run.output.find("of which floor (25.0 % of pixels"), std::string::npos) << run.output;
  std::ifstream file(path("scores.json"));
  const nlohmann::json refined = nlohmann::json::parse(file)["reflectance"]["refined"];
  const nlohmann::json& split = refined["smse_by_surface"];
  ASSERT_TRUE(split.is_object()) << refined.dump();
  double sum = 0;
  for (const auto& [name, part] : split.items()) sum += part["smse_full"].get<double>();
  EXPECT_NEAR(sum, refined["smse"]["full"].get<double>(), 1e-12);
  EXPECT_DOUBLE_EQ(split["floor"]["share"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(split["wall"]["share"].get<double>(), 0.75);
  EXPECT_GT(split["floor"]["smse_full"].get<double>(), split["wall"]["smse_full"].get<double>());
}

TEST_F(EvalCli, SizeMismatchFailsWithOneLineAndNoJson) {
  rig::writeExr(path("gt/depth.exr"), depth(16, 1.f));
  rig::writeExr(path("pred/depth.exr"), depth(8, 1.f));
  const RigRun run = runRig("eval --gt " + path("gt") + " --pred " + path("pred") + " --json " +
                            path("scores.json"));
  EXPECT_EQ(run.exitCode, 1);
  EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
  EXPECT_NE(run.output.find("16x8"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("32x16"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(path("scores.json")));
  // Nothing half-written either: the folder holds only what the test made.
  EXPECT_EQ(std::distance(fs::directory_iterator(root_), fs::directory_iterator()), 2);
}

}  // namespace
