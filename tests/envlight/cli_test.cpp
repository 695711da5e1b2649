// Tests of `rig light` and `rig insert`: outputs on a small room, exit codes, one-line errors.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "pipeline/core/color.h"
#include "pipeline/core/image_io.h"
#include "tests/envlight/scenes.h"
#include "tests/support/rig_cli.h"

namespace {

namespace fs = std::filesystem;

using rig::testing::RigRun;
using rig::testing::runRig;
const std::string kRig = rig::testing::rigBinary();

class LightCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kRig)) GTEST_SKIP() << kRig << " is not built";
    root_ = fs::temp_directory_path() /
            ("rig_light_cli_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    const auto room = rig::test::sphereRoom(32, 2.0);
    rig::writeExr(path("top.exr"), room.linear);
    rig::writeExr(path("depth.exr"), room.depth);
    rig::writeExr(path("small_depth.exr"), cv::Mat(16, 32, CV_32F, cv::Scalar(2)));
    rig::writeExr(path("square_depth.exr"), cv::Mat(32, 32, CV_32F, cv::Scalar(2)));
    rig::writeExr(path("zero_depth.exr"), cv::Mat(32, 64, CV_32F, cv::Scalar(0)));
  }
  void TearDown() override {
    if (!root_.empty()) fs::remove_all(root_);
  }
  std::string path(const std::string& name) const { return (root_ / name).string(); }
  std::string inputs(const std::string& depth = "depth.exr") const {
    return "--top " + path("top.exr") + " --depth " + path(depth);
  }
  fs::path root_;
};

TEST_F(LightCli, LightWritesAFiniteMapAndAPreview) {
  const RigRun run =
      runRig("light " + inputs() + " --at 0.3,-0.2,0.5 --size 16x32 --out " + path("map.exr"));
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const cv::Mat map = rig::readExr(path("map.exr"));
  EXPECT_EQ(map.size(), cv::Size(32, 16));
  EXPECT_TRUE(cv::checkRange(map));
  EXPECT_EQ(rig::readPng(path("map.png")).size(), cv::Size(32, 16));
}

TEST_F(LightCli, LightRejectsBadInputWithOneLine) {
  struct Case {
    std::string arguments;
    int exitCode;
    std::string mentions;
  };
  const std::string out = " --out " + path("map.exr");
  const Case cases[] = {
      {inputs() + " --at 0,0,0" + out, 1, "camera centre"},
      {inputs() + " --at 0,0,2.5" + out, 1, "inside the scene geometry"},
      {inputs("small_depth.exr") + " --at 0,0,1" + out, 1, "small_depth.exr"},
      {inputs("square_depth.exr") + " --at 0,0,1" + out, 1, "square_depth.exr"},
      {inputs("zero_depth.exr") + " --at 0,0,1" + out, 1, "no valid depth"},
      {inputs("missing.exr") + " --at 0,0,1" + out, 1, "missing.exr"},
      {inputs() + " --at 0,0,1 --out " + path("map.png"), 2, "must end in .exr"},
      {inputs() + " --at 0,0,1 --size 16x16" + out, 2, "--size"},
  };
  for (const Case& c : cases) {
    const RigRun run = runRig("light " + c.arguments);
    EXPECT_TRUE(rig::testing::isOneLineRefusal(run, c.exitCode, c.mentions)) << c.arguments;
    EXPECT_FALSE(fs::exists(path("map.exr"))) << "left an output behind: " << c.arguments;
  }
}

// The map and its preview are written together: when the preview cannot be written (a folder
// is in its way) there is no new map either, and no temporary file left.
TEST_F(LightCli, LightWritesBothFilesOrNeither) {
  fs::create_directories(path("map.png"));
  const RigRun run =
      runRig("light " + inputs() + " --at 0.3,-0.2,0.5 --size 16x32 --out " + path("map.exr"));
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "map.png")) << run.output;
  EXPECT_FALSE(fs::exists(path("map.exr")));
  EXPECT_FALSE(fs::exists(path("map.partial.exr")));
  EXPECT_FALSE(fs::exists(path("map.partial.png")));
}

TEST_F(LightCli, InsertDrawsSpheresIntoTheTopImage) {
  const RigRun run = runRig("insert " + inputs() + " --at 0.2,0.1,1.0 --radius 0.3 --out " +
                            path("composite.png"));
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const cv::Mat composite = rig::readPng(path("composite.png"));
  const cv::Mat top = rig::linearToSrgb8(rig::readExr(path("top.exr")));
  ASSERT_EQ(composite.size(), top.size());
  cv::Mat differs;
  cv::compare(composite.reshape(1), top.reshape(1), differs, cv::CMP_NE);
  const int changed = cv::countNonZero(differs);
  // Two spheres of 0.3 m at about 1 m cover a few dozen of the 2048 pixels, not the image.
  EXPECT_GT(changed, 20);
  EXPECT_LT(changed, 3 * 400);
}

TEST_F(LightCli, InsertRejectsBadInputWithOneLine) {
  struct Case {
    std::string arguments;
    int exitCode;
    std::string mentions;
  };
  const std::string out = " --out " + path("composite.png");
  const Case cases[] = {
      {inputs() + " --at 0,0,0.5 --radius 0.6" + out, 1,
       "--radius 0.6 m: the sphere would contain the camera"},
      {inputs() + " --at 0,0,2.5" + out, 1, "inside the scene geometry"},
      {inputs() + " --at 0,0,1 --radius 0" + out, 2, "--radius"},
      {inputs() + " --at 0,0,1 --material glass" + out, 2, "--material"},
      {inputs() + " --at 0,0,1 --out " + path("composite.exr"), 2, "must end in .png"},
  };
  for (const Case& c : cases) {
    const RigRun run = runRig("insert " + c.arguments);
    EXPECT_TRUE(rig::testing::isOneLineRefusal(run, c.exitCode, c.mentions)) << c.arguments;
    EXPECT_FALSE(fs::exists(path("composite.png"))) << "left an output behind: " << c.arguments;
  }
}

}  // namespace
