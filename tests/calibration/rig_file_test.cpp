// Tests of rig.yaml: round trip, and refusal of malformed, other-version and other-size files.
#include "calibration/rig_file.h"

#include "calibration/rectification.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "pipeline/core/error.h"

namespace rig::calibration {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

lens::FisheyeLens sampleLens(double seed) {
  lens::FisheyeLens lens;
  lens.fovDegrees = 193.5 + seed;
  lens.focal = 402.25 + seed;
  lens.centre = {639.5 + seed, 641.25 - seed};
  lens.distortion = {0.0123 * seed, -0.00456, 0.000789, -1.5e-5};
  lens.rotation = Eigen::AngleAxisd(0.02 + seed, Eigen::Vector3d(1, -2, 0.5).normalized()).matrix();
  return lens;
}

RigCalibration sampleRig() {
  RigCalibration rig;
  rig.date = "2026-12-12T06:00:00Z";
  for (CameraCalibration* camera : {&rig.top, &rig.bottom}) {
    const double seed = camera == &rig.top ? 0.1 : 0.3;
    camera->serial = camera == &rig.top ? "R21K0A1" : "R21K0B2";
    camera->frameWidth = 2560;
    camera->frameHeight = 1280;
    camera->front = sampleLens(seed);
    camera->rear = sampleLens(seed + 0.05);
    camera->frontRmsPixels = 0.21 + seed;
    camera->rearRmsPixels = 0.34 + seed;
  }
  rig.bottomToTopRotation =
      Eigen::AngleAxisd(0.004, Eigen::Vector3d(0.3, 0.1, 1).normalized()).matrix();
  rig.bottomToTopTranslation = {0.001, 0.1498, -0.0007};
  rig.baselineMetres = rig.bottomToTopTranslation.norm();
  const Rectification rectification =
      rectifyingRotations(rig.bottomToTopRotation, rig.bottomToTopTranslation);
  rig.topRectification = rectification.top;
  rig.bottomRectification = rectification.bottom;
  rig.residualDisparityPixels = 0.07;
  rig.viewsUsed = 17;
  rig.viewsRejected = 3;
  return rig;
}

class RigFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rig_file_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string writtenText() {
    writeRigFile(path("rig.yaml"), sampleRig());
    std::ifstream in(path("rig.yaml"));
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  // Writes the sample rig with one textual substitution and returns the reader's message.
  std::string errorAfterEdit(const std::string& pattern, const std::string& replacement) {
    const std::string original = writtenText();
    const std::string edited = std::regex_replace(original, std::regex(pattern), replacement,
                                                  std::regex_constants::format_first_only);
    EXPECT_NE(edited, original) << "pattern " << pattern << " did not match";
    std::ofstream(path("edited.yaml")) << edited;
    try {
      readRigFile(path("edited.yaml"));
    } catch (const Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "edited file was accepted: " << pattern << " -> " << replacement;
    return {};
  }

  fs::path dir_;
};

void expectLensNear(const lens::FisheyeLens& a, const lens::FisheyeLens& b) {
  EXPECT_NEAR(a.fovDegrees, b.fovDegrees, 1e-12);
  EXPECT_NEAR(a.focal, b.focal, 1e-12);
  EXPECT_NEAR((a.centre - b.centre).norm(), 0.0, 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.distortion[i], b.distortion[i], 1e-15);
  EXPECT_NEAR((a.rotation - b.rotation).norm(), 0.0, 1e-12);
}

TEST_F(RigFileTest, RoundTripKeepsEveryField) {
  const RigCalibration rig = sampleRig();
  writeRigFile(path("rig.yaml"), rig);
  const RigCalibration back = readRigFile(path("rig.yaml"));
  EXPECT_EQ(back.date, rig.date);
  EXPECT_EQ(back.top.serial, "R21K0A1");
  EXPECT_EQ(back.bottom.serial, "R21K0B2");
  EXPECT_EQ(back.bottom.frameWidth, 2560);
  EXPECT_EQ(back.bottom.frameHeight, 1280);
  expectLensNear(back.top.front, rig.top.front);
  expectLensNear(back.top.rear, rig.top.rear);
  expectLensNear(back.bottom.front, rig.bottom.front);
  expectLensNear(back.bottom.rear, rig.bottom.rear);
  EXPECT_DOUBLE_EQ(back.top.frontRmsPixels, rig.top.frontRmsPixels);
  EXPECT_DOUBLE_EQ(back.bottom.rearRmsPixels, rig.bottom.rearRmsPixels);
  EXPECT_NEAR((back.bottomToTopRotation - rig.bottomToTopRotation).norm(), 0.0, 1e-12);
  EXPECT_NEAR((back.bottomToTopTranslation - rig.bottomToTopTranslation).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(back.baselineMetres, rig.baselineMetres);
  EXPECT_NEAR((back.topRectification - rig.topRectification).norm(), 0.0, 1e-12);
  EXPECT_NEAR((back.bottomRectification - rig.bottomRectification).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(back.residualDisparityPixels, 0.07);
  EXPECT_EQ(back.viewsUsed, 17);
  EXPECT_EQ(back.viewsRejected, 3);
}

TEST_F(RigFileTest, FileIsVersionedYaml) {
  const std::string text = writtenText();
  EXPECT_EQ(text.rfind("%YAML", 0), 0u);
  EXPECT_THAT(text, HasSubstr("rig_calibration_version: 1"));
}

TEST_F(RigFileTest, RefusesOtherVersion) {
  EXPECT_THAT(errorAfterEdit("rig_calibration_version: 1", "rig_calibration_version: 2"),
              HasSubstr("rig_calibration_version' is 2"));
}

TEST_F(RigFileTest, RefusesMissingField) {
  const std::string message = errorAfterEdit("baseline_metres: [^\n]*\n", "");
  EXPECT_THAT(message, HasSubstr("edited.yaml"));
  EXPECT_THAT(message, HasSubstr("'baseline_metres' is missing"));
}

TEST_F(RigFileTest, RefusesWrongTypes) {
  EXPECT_THAT(errorAfterEdit("focal: [^\n]*", "focal: wide"),
              HasSubstr("'top.front.focal' is not a number"));
  EXPECT_THAT(errorAfterEdit("frame_height: 1280", "frame_height: 1280.5"),
              HasSubstr("'top.frame_height' is not an integer"));
}

// OpenCV keeps YAML integers in 32 bits and wraps larger ones silently: 2^32 + 1280 would read
// as a valid 1280. The reader names the line and the value instead.
TEST_F(RigFileTest, RefusesIntegersWiderThan32Bits) {
  const std::string message = errorAfterEdit("frame_height: 1280", "frame_height: 4294968576");
  EXPECT_THAT(message, HasSubstr("edited.yaml:"));
  EXPECT_THAT(message, HasSubstr("the integer 4294968576 does not fit 32 bits"));
  EXPECT_THAT(errorAfterEdit("views_used: [0-9]+", "views_used: -2147483649"),
              HasSubstr("the integer -2147483649 does not fit 32 bits"));
  EXPECT_THAT(errorAfterEdit("views_rejected: [0-9]+", "views_rejected: 99999999999999999999"),
              HasSubstr("the integer 99999999999999999999 does not fit 32 bits"));
}

// The scan looks only at plain integers: the largest int, digits inside the quoted date and
// long reals still read.
TEST_F(RigFileTest, IntegerScanLeavesRealsDatesAndInt32Alone) {
  const std::string original = writtenText();
  std::string edited = std::regex_replace(original, std::regex("views_rejected: [0-9]+"),
                                          "views_rejected: 2147483647 # 99999999999");
  edited = std::regex_replace(edited, std::regex("date: [^\n]*"),
                              "date: \"2026-12-24T10:00:00Z 99999999999\"");
  ASSERT_NE(edited, original);
  std::ofstream(path("edited.yaml")) << edited;
  const RigCalibration rig = readRigFile(path("edited.yaml"));
  EXPECT_EQ(rig.viewsRejected, 2147483647);
  EXPECT_EQ(rig.date, "2026-12-24T10:00:00Z 99999999999");
}

TEST_F(RigFileTest, RefusesInconsistentValues) {
  EXPECT_THAT(errorAfterEdit("frame_width: 2560", "frame_width: 2000"),
              HasSubstr("'top.frame_width' must be twice frame_height"));
  EXPECT_THAT(errorAfterEdit("baseline_metres: [^\n]*", "baseline_metres: 0.2"),
              HasSubstr("differs from the length"));
  EXPECT_THAT(errorAfterEdit("fov_degrees: [^\n]*", "fov_degrees: -5."),
              HasSubstr("'top.front.fov_degrees' must be in (0, 360)"));
}

// Geometry that no calibration of this rig gives: a lens centre off the frame, a distortion
// that folds the image over inside the field of view, a rectification edited or from another
// rig (it must follow from the stored pose).
TEST_F(RigFileTest, RefusesImpossibleGeometry) {
  EXPECT_THAT(errorAfterEdit("(centre: !!opencv-matrix[^\\[]*\\[ *)[-0-9.e+]+", "$015000.0"),
              HasSubstr("'top.front.centre' lies outside the 2560x1280 frame"));
  EXPECT_THAT(errorAfterEdit("(distortion: !!opencv-matrix[^\\[]*\\[ *)[-0-9.e+]+", "$01-1.0"),
              HasSubstr("'top.front.distortion' makes the radius stop increasing"));
  EXPECT_THAT(errorAfterEdit("(top_rectification: !!opencv-matrix[^\\[]*\\[)[^\\]]*",
                             "$01 1., 0., 0., 0., 1., 0., 0., 0., 1. "),
              HasSubstr("'top_rectification' does not follow from bottom_to_top_rotation"));
}

TEST_F(RigFileTest, RefusesNonRotation) {
  // Scale the first entry of the first stored rotation (the top front lens).
  EXPECT_THAT(errorAfterEdit("(rotation: !!opencv-matrix[^\\[]*\\[ *)[-0-9.e]+", "$012.0"),
              HasSubstr("'top.front.rotation' is not a rotation matrix"));
}

TEST_F(RigFileTest, RefusesGarbageAndMissingFiles) {
  std::ofstream(path("garbage.yaml")) << "this is: [not: closed\n";
  EXPECT_THROW(readRigFile(path("garbage.yaml")), Error);
  try {
    readRigFile(path("absent.yaml"));
    FAIL() << "missing file accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("absent.yaml"));
  }
}

TEST_F(RigFileTest, FrameSizeCheckNamesBothSizes) {
  const RigCalibration rig = sampleRig();
  EXPECT_NO_THROW(requireFrameSize(rig.top, 2560, 1280, "rig.yaml"));
  try {
    requireFrameSize(rig.top, 1920, 960, "rig.yaml");
    FAIL() << "other frame size accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("rig.yaml: calibrated for 2560x1280"));
    EXPECT_THAT(e.what(), HasSubstr("1920x960"));
  }
}

TEST_F(RigFileTest, WriteToUnwritablePlaceNamesThePath) {
  const std::string bad = path("no_such_dir/rig.yaml");
  try {
    writeRigFile(bad, sampleRig());
    FAIL() << "write into a missing directory succeeded";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_dir/rig.yaml"));
  }
  EXPECT_FALSE(fs::exists(bad));
}

}  // namespace
}  // namespace rig::calibration
