// Tests of `rig depth`: outputs on a small room, and the folders it must not write into.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "pipeline/core/checksum.h"
#include "pipeline/core/image_io.h"
#include "tests/support/rig_cli.h"

namespace rig {
namespace {

namespace fs = std::filesystem;
using rig::testing::runRig;

class DepthCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(rig::testing::rigBinary())) GTEST_SKIP() << "rig is not built";
    root_ = fs::temp_directory_path() / ("rig_depth_cli_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    const auto synth = runRig("synth --seed 2 --size 64x128 --out " + room());
    ASSERT_EQ(synth.exitCode, 0) << synth.output;
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string room(const std::string& name = "") const {
    return name.empty() ? (root_ / "room").string() : (root_ / "room" / name).string();
  }
  std::string pair() const {
    return "--top " + room("top.png") + " --bottom " + room("bottom.png") + " --baseline 0.2";
  }
  fs::path root_;
};

TEST_F(DepthCli, WritesDepthConfidencePreviewAndPoints) {
  const fs::path out = root_ / "depth";
  const auto run = runRig("depth " + pair() + " --out " + out.string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  for (const char* name : {"depth.exr", "depth.png", "confidence.exr", "points.ply"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  EXPECT_EQ(readExr((out / "depth.exr").string()).size(), cv::Size(128, 64));
}

// Numbers that leave nothing to search are refused by name, with no folder written.
TEST_F(DepthCli, RefusesBaselinesAndRangesThatLeaveNothingToSearch) {
  const fs::path out = root_ / "bad";
  for (const std::string& bad : {std::string("--baseline 1e300"), std::string("--baseline 0"),
                                 std::string("--min-depth 1e300")}) {
    const std::string args =
        bad.rfind("--baseline", 0) == 0
            ? "--top " + room("top.png") + " --bottom " + room("bottom.png") + " " + bad
            : pair() + " " + bad;
    const auto run = runRig("depth " + args + " --out " + out.string());
    EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 2, bad.substr(0, bad.find(' '))))
        << bad << ": " << run.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

// Into a rig synth room the results would replace its ground-truth depth.exr.
TEST_F(DepthCli, RefusesToOverwriteARoomsGroundTruth) {
  const std::string truth = sha256OfFile(room("depth.exr"));
  const auto run = runRig("depth " + pair() + " --out " + room());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "ground-truth depth.exr")) << run.output;
  EXPECT_EQ(sha256OfFile(room("depth.exr")), truth);
}

}  // namespace
}  // namespace rig
