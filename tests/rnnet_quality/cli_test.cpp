// `rig rnnet` from the command line: outputs with the shipped model, one-line errors for bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "pipeline/core/image_io.h"
#include "pipeline/rnnet/image_detail.h"
#include "tests/support/rig_cli.h"

namespace {

namespace fs = std::filesystem;

using rig::testing::RigRun;
using rig::testing::runRig;

const std::string kRig = rig::testing::rigBinary();
const fs::path kInt8Model = fs::path(RIG_MODELS_DIR) / RIG_SHIPPED_INT8_MODEL;

class RnnetCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kRig)) GTEST_SKIP() << kRig << " is not built";
    root_ = fs::temp_directory_path() /
            ("rig_rnnet_cli_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    // A 128x256 room-like input: colour gradient, depth of a sphere of radius 2 m.
    cv::Mat top(128, 256, CV_8UC3), depth(128, 256, CV_32F, cv::Scalar(2.0f));
    for (int y = 0; y < top.rows; ++y)
      for (int x = 0; x < top.cols; ++x) top.at<cv::Vec3b>(y, x) = cv::Vec3b(x % 256, 2 * y, 128);
    rig::writePng((root_ / "top.png").string(), top);
    rig::writeExr((root_ / "depth.exr").string(), depth);
    rig::writeExr((root_ / "small_depth.exr").string(), cv::Mat(64, 128, CV_32F, cv::Scalar(2.0f)));
  }
  void TearDown() override {
    if (!root_.empty()) fs::remove_all(root_);
  }
  std::string in(const std::string& name) const { return (root_ / name).string(); }
  // A rows x 2 rows input, top<rows>.png (stripes and gradients the net's output follows) and
  // depth<rows>.exr (a sphere of radius `metres`).
  void writePatternedInput(int rows, float metres) const {
    const int step = rows / 128;
    cv::Mat top(rows, 2 * rows, CV_8UC3), depth(rows, 2 * rows, CV_32F, cv::Scalar(metres));
    for (int y = 0; y < top.rows; ++y)
      for (int x = 0; x < top.cols; ++x)
        top.at<cv::Vec3b>(y, x) =
            cv::Vec3b((x / step) % 256, 2 * y / step, (x / (8 * step)) % 2 ? 200 : 40);
    rig::writePng(in("top" + std::to_string(rows) + ".png"), top);
    rig::writeExr(in("depth" + std::to_string(rows) + ".exr"), depth);
  }
  // `rig rnnet` on that input with extra options into `out`; its reflectance (empty on failure).
  cv::Mat reflectanceOfPatternedInput(int rows, const std::string& extra, const std::string& out,
                                      std::string* output = nullptr) const {
    const std::string stem = std::to_string(rows);
    const RigRun run = runRig("rnnet --top " + in("top" + stem + ".png") + " --depth " +
                              in("depth" + stem + ".exr") + extra + " --out " + in(out));
    EXPECT_EQ(run.exitCode, 0) << run.output;
    if (output) *output = run.output;
    return rig::readExr(in(out + "/reflectance.exr"));
  }
  fs::path root_;
};

TEST_F(RnnetCli, WritesFourOutputsWithTheShippedModel) {
  if (!fs::exists(kInt8Model)) GTEST_SKIP() << "no shipped model at " << kInt8Model;
  const RigRun run = runRig("rnnet --top " + in("top.png") + " --depth " + in("depth.exr") +
                            " --threads 1 --out " + in("out"));
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const cv::Mat normal = rig::readExr(in("out/normal.exr"));
  const cv::Mat reflectance = rig::readExr(in("out/reflectance.exr"));
  ASSERT_EQ(normal.size(), cv::Size(256, 128));
  ASSERT_EQ(reflectance.size(), cv::Size(256, 128));
  EXPECT_EQ(rig::readPng(in("out/normal.png")).size(), cv::Size(256, 128));
  EXPECT_EQ(rig::readPng(in("out/reflectance.png")).size(), cv::Size(256, 128));
  for (int y = 0; y < 128; y += 7)
    for (int x = 0; x < 256; x += 5) {
      EXPECT_NEAR(cv::norm(normal.at<cv::Vec3f>(y, x)), 1.0, 1e-3);
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(reflectance.at<cv::Vec3f>(y, x)[c], 0.f);
        EXPECT_LE(reflectance.at<cv::Vec3f>(y, x)[c], 1.f);
      }
    }
}

// --mirror is the mean of the direct run and the run on the mirrored panorama, mirrored back:
// checked against two plain runs (the top image's gradient makes the two runs differ).
TEST_F(RnnetCli, MirrorAveragesTheDirectAndTheMirroredRun) {
  if (!fs::exists(kInt8Model)) GTEST_SKIP() << "no shipped model at " << kInt8Model;
  cv::Mat flippedTop, flippedDepth;
  cv::flip(rig::readPng(in("top.png")), flippedTop, 1);
  cv::flip(rig::readExr(in("depth.exr")), flippedDepth, 1);
  rig::writePng(in("flipped.png"), flippedTop);
  rig::writeExr(in("flipped.exr"), flippedDepth);
  const auto rnnet = [&](const std::string& top, const std::string& depth, const std::string& out,
                         const std::string& extra) {
    const RigRun run = runRig("rnnet --top " + in(top) + " --depth " + in(depth) + " --threads 1" +
                              extra + " --out " + in(out));
    EXPECT_EQ(run.exitCode, 0) << run.output;
    return rig::readExr(in(out + "/reflectance.exr"));
  };
  const cv::Mat direct = rnnet("top.png", "depth.exr", "direct", "");
  const cv::Mat flippedRun = rnnet("flipped.png", "flipped.exr", "flipped", "");
  const cv::Mat averaged = rnnet("top.png", "depth.exr", "mirror", " --mirror");
  ASSERT_FALSE(direct.empty() || flippedRun.empty() || averaged.empty());
  cv::Mat mirroredBack, expected;
  cv::flip(flippedRun, mirroredBack, 1);
  cv::addWeighted(direct, 0.5, mirroredBack, 0.5, 0.0, expected);
  EXPECT_GT(cv::norm(direct, mirroredBack, cv::NORM_INF), 1e-3);  // the two runs differ
  EXPECT_LT(cv::norm(averaged, expected, cv::NORM_INF), 1e-5);
}

// The folder appears whole: nothing is left under its name or as .partial when it cannot be
// written (a file in the way), and an existing folder keeps its other files.
TEST_F(RnnetCli, OutputFolderIsWrittenWholeOrNotAtAll) {
  if (!fs::exists(kInt8Model)) GTEST_SKIP() << "no shipped model at " << kInt8Model;
  std::ofstream(in("blocked")) << "a file where the folder should go";
  const RigRun blocked = runRig("rnnet --top " + in("top.png") + " --depth " + in("depth.exr") +
                                " --threads 1 --out " + in("blocked"));
  EXPECT_TRUE(rig::testing::isOneLineRefusal(blocked, 1, "blocked"));
  EXPECT_FALSE(fs::exists(in("blocked.partial")));
  fs::create_directories(in("kept"));
  std::ofstream(in("kept/notes.txt")) << "mine";
  const RigRun kept = runRig("rnnet --top " + in("top.png") + " --depth " + in("depth.exr") +
                             " --threads 1 --out " + in("kept"));
  ASSERT_EQ(kept.exitCode, 0) << kept.output;
  EXPECT_TRUE(fs::exists(in("kept/notes.txt")));
  EXPECT_TRUE(fs::exists(in("kept/normal.exr")));
  EXPECT_FALSE(fs::exists(in("kept.partial")));
}

TEST_F(RnnetCli, MissingModelIsOneErrorLine) {
  const RigRun run = runRig("rnnet --top " + in("top.png") + " --depth " + in("depth.exr") +
                            " --model " + in("none.rnm") + " --out " + in("out"));
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "none.rnm"));
  EXPECT_FALSE(fs::exists(in("out")));
}

TEST_F(RnnetCli, CorruptModelIsOneErrorLine) {
  std::ofstream(in("bad.rnm")) << "this is not a model file, just some text";
  const RigRun run = runRig("rnnet --top " + in("top.png") + " --depth " + in("depth.exr") +
                            " --model " + in("bad.rnm") + " --out " + in("out"));
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "bad.rnm"));
}

TEST_F(RnnetCli, SizeMismatchIsOneErrorLine) {
  if (!fs::exists(kInt8Model)) GTEST_SKIP() << "no shipped model at " << kInt8Model;
  const RigRun run = runRig("rnnet --top " + in("top.png") + " --depth " + in("small_depth.exr") +
                            " --out " + in("out"));
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "small_depth.exr"));
}

TEST_F(RnnetCli, MissingTopIsOneErrorLine) {
  if (!fs::exists(kInt8Model)) GTEST_SKIP() << "no shipped model at " << kInt8Model;
  const RigRun run = runRig("rnnet --top " + in("absent.png") + " --depth " + in("depth.exr") +
                            " --out " + in("out"));
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "absent.png"));
}

// The net runs at --net-height rows (default: the training size, 256, as in `rig process`) and
// its outputs come back at the input's size; a height at or above the input's runs at that size.
TEST_F(RnnetCli, NetHeightRunsTheNetSmallerAndEnlargesItsOutputs) {
  if (!fs::exists(kInt8Model)) GTEST_SKIP() << "no shipped model at " << kInt8Model;
  writePatternedInput(256, 2.0f);
  const auto rnnet = [&](const std::string& extra, const std::string& out) {
    return reflectanceOfPatternedInput(256, " --threads 1" + extra, out);
  };
  const cv::Mat byDefault = rnnet("", "default");
  const cv::Mat fullSize = rnnet(" --net-height 0", "full");
  const cv::Mat half = rnnet(" --net-height 128", "half");
  ASSERT_FALSE(byDefault.empty() || fullSize.empty() || half.empty());
  EXPECT_EQ(half.size(), cv::Size(512, 256));
  EXPECT_EQ(cv::norm(byDefault, fullSize, cv::NORM_INF), 0.0);  // 256 rows is the input's size
  EXPECT_GT(cv::norm(half, fullSize, cv::NORM_INF), 1e-3);
}

// --detail A multiplies the enlarged reflectance by the image's own detail (image over its
// reduced-and-enlarged copy)^A: the same as transferImageDetail on the plain run, off by default.
TEST_F(RnnetCli, DetailPutsTheImagesFineStructureBackIntoTheEnlargedReflectance) {
  if (!fs::exists(kInt8Model)) GTEST_SKIP() << "no shipped model at " << kInt8Model;
  writePatternedInput(256, 2.0f);
  const auto rnnet = [&](const std::string& extra, const std::string& out) {
    return reflectanceOfPatternedInput(256, " --threads 1 --net-height 128" + extra, out);
  };
  const cv::Mat plain = rnnet("", "plain");
  const cv::Mat detailed = rnnet(" --detail 1", "detailed");
  ASSERT_FALSE(plain.empty() || detailed.empty());
  cv::Mat image = rig::readPng(in("top256.png")), imageF;
  image.convertTo(imageF, CV_32FC3, 1.0 / 255.0);
  const cv::Mat expected = rig::rnnet::transferImageDetail(plain, imageF, 128, 1.0);
  EXPECT_GT(cv::norm(detailed, plain, cv::NORM_INF), 1e-2) << "the detail changed nothing";
  EXPECT_LT(cv::norm(detailed, expected, cv::NORM_INF), 1e-4);
  const RigRun refused = runRig("rnnet --top " + in("top256.png") + " --depth " +
                                in("depth256.exr") + " --detail -1 --out " + in("bad"));
  EXPECT_NE(refused.exitCode, 0);
  EXPECT_NE(refused.output.find("--detail"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(in("bad")));
}

// On a 512x1024 input, the default is the training size: the same outputs as --net-height 256,
// at the input's size, and the summary line says where the net ran.
TEST_F(RnnetCli, NetHeightDefaultsTo256OnALargerInput) {
  if (!fs::exists(kInt8Model)) GTEST_SKIP() << "no shipped model at " << kInt8Model;
  writePatternedInput(512, 3.0f);
  const auto rnnet = [&](const std::string& extra, const std::string& out) {
    std::string output;
    const cv::Mat reflectance =
        reflectanceOfPatternedInput(512, " --threads 2" + extra, out, &output);
    EXPECT_NE(output.find("net at 512x256"), std::string::npos) << output;
    return reflectance;
  };
  const cv::Mat byDefault = rnnet("", "default");
  const cv::Mat at256 = rnnet(" --net-height 256", "at256");
  ASSERT_FALSE(byDefault.empty() || at256.empty());
  EXPECT_EQ(byDefault.size(), cv::Size(1024, 512));
  EXPECT_EQ(cv::norm(byDefault, at256, cv::NORM_INF), 0.0);
}

TEST_F(RnnetCli, NetHeightTheModelCannotRunIsOneErrorLine) {
  if (!fs::exists(kInt8Model)) GTEST_SKIP() << "no shipped model at " << kInt8Model;
  const RigRun run = runRig("rnnet --top " + in("top.png") + " --depth " + in("depth.exr") +
                            " --net-height 100 --out " + in("out"));
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "--net-height 100"));
  EXPECT_FALSE(fs::exists(in("out")));
}

}  // namespace

// `rig rnnet-quantize` on one room folder: an int8 model `rig rnnet` runs, with and without
// --depth-max, and one-line refusals for a bad --depth-max and an empty calibration folder.
class RnnetQuantizeCli : public RnnetCli {
 protected:
  void SetUp() override {
    RnnetCli::SetUp();
    if (IsSkipped()) return;
    if (!fs::exists(kFloatModel)) GTEST_SKIP() << "no shipped model at " << kFloatModel;
    fs::create_directories(root_ / "calib" / "room0");
    fs::copy_file(root_ / "top.png", root_ / "calib" / "room0" / "top.png");
    fs::copy_file(root_ / "depth.exr", root_ / "calib" / "room0" / "depth.exr");
  }
  const fs::path kFloatModel = fs::path(RIG_MODELS_DIR) / RIG_SHIPPED_FLOAT_MODEL;
};

TEST_F(RnnetQuantizeCli, WritesAnInt8ModelThatRunsAndDepthMaxChangesIt) {
  for (const std::string depthMax : {"0", "40"}) {
    const std::string model = in("int8_" + depthMax + ".rnm");
    const RigRun quantize = runRig("rnnet-quantize --model " + kFloatModel.string() + " --calib " +
                                   in("calib") + " --depth-max " + depthMax + " --out " + model);
    ASSERT_EQ(quantize.exitCode, 0) << quantize.output;
    const RigRun run = runRig("rnnet --top " + in("top.png") + " --depth " + in("depth.exr") +
                              " --model " + model + " --out " + in("out_" + depthMax));
    ASSERT_EQ(run.exitCode, 0) << run.output;
    EXPECT_TRUE(fs::exists(in("out_" + depthMax + "/reflectance.exr")));
  }
  // The 2 m calibration room sets the shared range, so 40 m rescales the depth channel.
  std::ifstream a(in("int8_0.rnm"), std::ios::binary), b(in("int8_40.rnm"), std::ios::binary);
  const std::string bytesA((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string bytesB((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_NE(bytesA, bytesB);
}

TEST_F(RnnetQuantizeCli, BadDepthMaxIsOneErrorLine) {
  const RigRun run = runRig("rnnet-quantize --model " + kFloatModel.string() + " --calib " +
                            in("calib") + " --depth-max -3 --out " + in("q.rnm"));
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 2, "--depth-max"));
  EXPECT_FALSE(fs::exists(in("q.rnm")));
}

TEST_F(RnnetQuantizeCli, DepthFileNamesTheCalibrationDepth) {
  // Only room1 has depth_stereo.exr: with --depth-file it is the one calibration room, and a
  // folder where no room has the file is refused by that name.
  fs::create_directories(root_ / "calib" / "room1");
  fs::copy_file(root_ / "top.png", root_ / "calib" / "room1" / "top.png");
  rig::writeExr((root_ / "calib" / "room1" / "depth_stereo.exr").string(),
                cv::Mat(128, 256, CV_32F, cv::Scalar(30.0f)));
  const RigRun stereo = runRig("rnnet-quantize --model " + kFloatModel.string() + " --calib " +
                               in("calib") + " --depth-file depth_stereo.exr --out " + in("s.rnm"));
  ASSERT_EQ(stereo.exitCode, 0) << stereo.output;
  EXPECT_NE(stereo.output.find("calibrated on 1 rooms"), std::string::npos) << stereo.output;
  fs::remove(root_ / "calib" / "room1" / "depth_stereo.exr");
  const RigRun none = runRig("rnnet-quantize --model " + kFloatModel.string() + " --calib " +
                             in("calib") + " --depth-file depth_stereo.exr --out " + in("n.rnm"));
  EXPECT_TRUE(rig::testing::isOneLineRefusal(none, 1, "depth_stereo.exr"));
  EXPECT_FALSE(fs::exists(in("n.rnm")));
}

TEST_F(RnnetQuantizeCli, CalibrationFolderWithoutRoomsIsOneErrorLine) {
  fs::create_directories(root_ / "empty");
  const RigRun run = runRig("rnnet-quantize --model " + kFloatModel.string() + " --calib " +
                            in("empty") + " --out " + in("q.rnm"));
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "no room folders"));
  EXPECT_FALSE(fs::exists(in("q.rnm")));
}
