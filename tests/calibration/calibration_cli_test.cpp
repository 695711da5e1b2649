// `rig calibrate` and `rig stitch` command lines: outputs of the right size, one-line refusals.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "calibration/lens_circle.h"
#include "calibration/rig_file.h"
#include "pipeline/core/image_io.h"
#include "tests/support/rig_cli.h"
#include "tools/synth/fisheye.h"

namespace rig::calibration {
namespace {

namespace fs = std::filesystem;
using rig::testing::lineCount;
using rig::testing::runRig;

// A dual-fisheye frame drawn directly (no room): a lens circle per half, each half a different
// grey, so a stitch can be checked for where each lens lands.
class CalibrationCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rig_calib_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    cv::Mat frame(128, 256, CV_8UC3, cv::Scalar(0, 0, 0));
    cv::circle(frame, cv::Point(64, 64), 62, cv::Scalar(200, 200, 200), cv::FILLED, cv::LINE_AA);
    cv::circle(frame, cv::Point(192, 64), 62, cv::Scalar(80, 80, 80), cv::FILLED, cv::LINE_AA);
    frame_ = (dir_ / "frame.png").string();
    writePng(frame_, frame);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
  std::string frame_;
};

TEST_F(CalibrationCliTest, StitchWithLensCirclesPutsEachLensOnItsSide) {
  const auto run = runRig("stitch --in " + frame_ + " --lens-circles --out " + path("eq.png"));
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const cv::Mat eq = readPng(path("eq.png"), true);
  ASSERT_EQ(eq.size(), cv::Size(256, 128));
  // Longitude 0 (column 128) looks through the front lens, +-180 (column 0) through the rear.
  EXPECT_NEAR(eq.at<uchar>(64, 128), 200, 3);
  EXPECT_NEAR(eq.at<uchar>(64, 2), 80, 3);
}

TEST_F(CalibrationCliTest, StitchRefusesAFrameOfAnotherSizeThanTheCalibration) {
  RigCalibration rig;
  rig.date = "2026-01-01T00:00:00Z";
  const cv::Mat frame = readPng(frame_);
  const auto lenses = lensGuesses(frame, 195.0);
  for (CameraCalibration* c : {&rig.top, &rig.bottom}) {
    c->serial = "x";
    c->frameWidth = 512;
    c->frameHeight = 256;
    c->front = lenses[0];
    c->rear = lenses[1];
  }
  rig.bottomToTopTranslation = Eigen::Vector3d(0, 0.2, 0);
  rig.baselineMetres = 0.2;
  writeRigFile(path("rig.yaml"), rig);
  const auto run = runRig("stitch --calib " + path("rig.yaml") + " --in " + frame_ +
                          " --camera bottom --rectify --out " + path("eq.png"));
  EXPECT_NE(run.exitCode, 0);
  EXPECT_EQ(lineCount(run.output), 1u) << run.output;
  EXPECT_NE(run.output.find("512x256"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("256x128"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(path("eq.png")));
  const auto camera = runRig("stitch --calib " + path("rig.yaml") + " --in " + frame_ +
                             " --camera left --out " + path("eq.png"));
  EXPECT_NE(camera.exitCode, 0);
  EXPECT_NE(camera.output.find("left"), std::string::npos) << camera.output;
}

TEST_F(CalibrationCliTest, CalibrateRefusesBadBoardsAndUnpairedCaptures) {
  const auto board = runRig("calibrate --images " + dir_.string() +
                            " --board 9by6 --square 0.04 --out " + path("rig.yaml"));
  EXPECT_NE(board.exitCode, 0);
  EXPECT_NE(board.output.find("9by6"), std::string::npos) << board.output;
  fs::copy_file(frame_, path("top_01.png"));
  const auto unpaired = runRig("calibrate --images " + dir_.string() +
                               " --board 9x6 --square 0.04 --out " + path("rig.yaml"));
  EXPECT_NE(unpaired.exitCode, 0);
  EXPECT_EQ(lineCount(unpaired.output), 1u) << unpaired.output;
  EXPECT_NE(unpaired.output.find("bottom_01.png"), std::string::npos) << unpaired.output;
  fs::copy_file(frame_, path("bottom_01.png"));
  const auto noBoard = runRig("calibrate --images " + dir_.string() +
                              " --board 9x6 --square 0.04 --out " + path("rig.yaml"));
  EXPECT_NE(noBoard.exitCode, 0);
  EXPECT_NE(noBoard.output.find("top.front"), std::string::npos) << noBoard.output;
  EXPECT_FALSE(fs::exists(path("rig.yaml")));
  // Numbers out of range are refused by name, not clamped or left to fail deep inside OpenCV.
  for (const std::string& bad : {std::string(" --fov 0.001"), std::string(" --fov 1e6"),
                                 std::string(" --min-views 0"), std::string(" --threads 0")}) {
    const auto refused = runRig("calibrate --images " + dir_.string() +
                                " --board 9x6 --square 0.04 --out " + path("rig.yaml") + bad);
    EXPECT_TRUE(rig::testing::isOneLineRefusal(refused, 2, bad.substr(1, bad.find(' ', 1) - 1)))
        << bad << ": " << refused.output;
  }
  EXPECT_FALSE(fs::exists(path("rig.yaml")));
}

}  // namespace
}  // namespace rig::calibration
