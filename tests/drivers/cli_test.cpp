// `rig record`, `rig replay` and `rig capture` end to end on a small synthetic room.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/program_launcher.h"
#include "tests/support/rig_cli.h"

namespace {

namespace fs = std::filesystem;

const std::string kRig = rig::testing::rigBinary();

class RigCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kRig)) GTEST_SKIP() << kRig << " is not built";
    char pattern[] = "/tmp/rig_cli_test_XXXXXX";
    dir_ = mkdtemp(pattern);
    // A tiny "room": two different 64x128 pictures, as rig synth would write them.
    cv::Mat top(64, 128, CV_8UC3), bottom(64, 128, CV_8UC3);
    cv::randu(top, cv::Scalar::all(0), cv::Scalar::all(255));
    cv::randu(bottom, cv::Scalar::all(0), cv::Scalar::all(255));
    fs::create_directories(dir_ + "/room");
    cv::imwrite(dir_ + "/room/top.png", top);
    cv::imwrite(dir_ + "/room/bottom.png", bottom);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  // Runs rig with `arguments`; returns its exit code, stderr in `errors`.
  int rig(const std::string& arguments, std::string* errors = nullptr) {
    const std::string err = dir_ + "/stderr.txt";
    const int status = std::system(
        (rig::testing::shellCommand(kRig) + " " + arguments + " >/dev/null 2>" + err).c_str());
    if (errors) {
      std::ifstream in(err);
      errors->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  nlohmann::json readJson(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
  }
  std::string dir_;
};

TEST_F(RigCli, RecordReplayCapture) {
  ASSERT_EQ(rig("record --room " + dir_ + "/room --out " + dir_ + "/rec --frames 12 --fps 15"), 0);
  const auto index = readJson(dir_ + "/rec/index.json");
  EXPECT_EQ(index["version"], 1);
  EXPECT_EQ(index["frames"].size(), 24u);
  EXPECT_EQ(index["button_events"].size(), 2u);

  ASSERT_EQ(rig("replay --rec " + dir_ + "/rec --json " + dir_ + "/clean.json"), 0);
  const auto clean = readJson(dir_ + "/clean.json");
  EXPECT_EQ(clean["cameras"]["top"]["frames"], 12);
  EXPECT_EQ(clean["cameras"]["bottom"]["frames"], 12);
  EXPECT_EQ(clean["pairs"]["count"], 12);
  EXPECT_NEAR(clean["cameras"]["top"]["interval_ms"].get<double>(), 1000.0 / 15, 1.0);
  EXPECT_LE(clean["pairs"]["abs_skew_max_ms"].get<double>(), 1000.0 / 30 + 3);

  ASSERT_EQ(rig("replay --rec " + dir_ +
                "/rec --drop 2 --corrupt 5 --unplug-at 8 "
                "--replug-after-ms 50 --json " +
                dir_ + "/faults.json"),
            0);
  const auto faults = readJson(dir_ + "/faults.json")["cameras"]["top"];
  EXPECT_EQ(faults["corrupt"], 1);
  EXPECT_EQ(faults["unplugs"], 1);
  EXPECT_EQ(faults["recoveries"], 1);
  EXPECT_GE(faults["dropped"].get<int>(), 2);  // frame 2, the unplug frame, and what was missed
  EXPECT_LE(faults["frames"].get<int>(), 9);

  ASSERT_EQ(rig("capture --replay " + dir_ + "/rec --out " + dir_ + "/pair"), 0);
  const cv::Mat top = cv::imread(dir_ + "/pair/top.png");
  const cv::Mat original = cv::imread(dir_ + "/room/top.png");
  ASSERT_FALSE(top.empty());
  EXPECT_EQ(cv::norm(top, original, cv::NORM_INF), 0) << "the captured frame is the recorded one";
  const auto capture = readJson(dir_ + "/pair/capture.json");
  EXPECT_EQ(capture["top"]["identity"]["serial"], "SYNTH-TOP");
  EXPECT_LE(std::abs(capture["skew_ms"].get<double>()), capture["max_skew_ms"].get<double>());
}

TEST_F(RigCli, BadInputIsOneClearLine) {
  std::string errors;
  EXPECT_EQ(rig("replay --rec " + dir_ + "/missing", &errors), 1);
  EXPECT_NE(errors.find(dir_ + "/missing/index.json"), std::string::npos) << errors;
  EXPECT_EQ(std::count(errors.begin(), errors.end(), '\n'), 1) << errors;
  EXPECT_EQ(rig("record --out " + dir_ + "/x", &errors), 2) << "neither --room nor cameras";
  ASSERT_EQ(rig("record --room " + dir_ + "/room --out " + dir_ + "/rec --frames 2"), 0);
  EXPECT_EQ(rig("replay --rec " + dir_ + "/rec --drop 1,x", &errors), 2);
  EXPECT_NE(errors.find("--drop"), std::string::npos) << errors;
  EXPECT_EQ(
      rig("capture --replay " + dir_ + "/rec --out " + dir_ + "/p --max-skew-ms 0.001", &errors),
      1);
  EXPECT_NE(errors.find("no synchronized pair"), std::string::npos) << errors;
  EXPECT_FALSE(fs::exists(dir_ + "/p/top.png")) << "nothing half-written";
}

}  // namespace
