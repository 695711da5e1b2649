// `rig synth` command line: bad input gives one clear line, a non-zero exit, no output folder.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/program_launcher.h"
#include "tests/support/rig_cli.h"

namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int exitCode = 0;
  std::string stderrText;
};

CommandResult runRig(const std::string& arguments) {
  // Per process: ctest runs these tests in parallel processes.
  const fs::path errors =
      fs::temp_directory_path() / ("rig_synth_cli_stderr_" + std::to_string(::getpid()) + ".txt");
  const std::string command = rig::testing::shellCommand(rig::testing::rigBinary()) + " " +
                              arguments + " >/dev/null 2>" + errors.string();
  const int status = std::system(command.c_str());
  std::ifstream in(errors);
  CommandResult run{WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                    {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()}};
  fs::remove(errors);
  return run;
}

int lineCount(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

class SynthCli : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() / ("rig_synth_cli_out_" + std::to_string(::getpid()));
    fs::remove_all(out_);
  }
  void expectRefused(const std::string& arguments, const std::string& mention) {
    const CommandResult run = runRig("synth --out " + out_.string() + " --size 32x64 " + arguments);
    EXPECT_NE(run.exitCode, 0) << arguments;
    EXPECT_EQ(lineCount(run.stderrText), 1) << run.stderrText;
    EXPECT_NE(run.stderrText.find(mention), std::string::npos) << run.stderrText;
    EXPECT_FALSE(fs::exists(out_)) << arguments;
    EXPECT_FALSE(fs::exists(out_.string() + ".partial")) << arguments;
  }
  fs::path out_;
};

TEST_F(SynthCli, BadSizeSeedBaselineAndProbeAreRefused) {
  expectRefused("--size 100x300", "--size");
  expectRefused("--seed abc", "--seed");
  expectRefused("--seed -3", "--seed");
  expectRefused("--baseline -1", "--baseline");
  expectRefused("--probe 1,2", "--probe");
  expectRefused("--probe 100,0,0", "outside the room");
  expectRefused("--checkerboard 1x5", "--checkerboard");
  expectRefused("--frobnicate 3", "--frobnicate");
  expectRefused("--sun-tall-window", "--sun-tall-window needs --sun");
  // Accepted before: 1e300 overflowed the float images and wrote an all-white room.
  expectRefused("--exposure 1e300", "--exposure: 1e300 is outside 1e-6 to 1e6");
  expectRefused("--exposure 1e-9", "--exposure: 1e-9 is outside");
  expectRefused("--exposure 0", "--exposure: must be > 0");
}

TEST_F(SynthCli, UnwritableOutputIsRefusedBeforeRendering) {
  const CommandResult run = runRig("synth --out /proc/rig_synth_cannot_write --size 32x64");
  EXPECT_NE(run.exitCode, 0);
  EXPECT_EQ(lineCount(run.stderrText), 1) << run.stderrText;
  EXPECT_NE(run.stderrText.find("/proc/rig_synth_cannot_write"), std::string::npos)
      << run.stderrText;
}

TEST_F(SynthCli, WritesTheLayoutAndHelpListsOptions) {
  const CommandResult run =
      runRig("synth --out " + out_.string() +
             " --size 32x64 --seed 9 --probe 0.1,0,0.1 --probe 0,0.05,0.1 --fisheye");
  ASSERT_EQ(run.exitCode, 0) << run.stderrText;
  for (const char* name :
       {"top.exr", "bottom.exr", "top.png", "bottom.png", "depth.exr", "normal.exr", "normal.png",
        "reflectance.exr", "reflectance.png", "shading.exr", "scene.json", "probe_0.exr",
        "probe_1.exr", "top_fisheye.png", "bottom_fisheye.png"}) {
    EXPECT_TRUE(fs::exists(out_ / name)) << name;
  }
  EXPECT_FALSE(fs::exists(out_.string() + ".partial"));
  fs::remove_all(out_);
  const CommandResult help = runRig("synth --help");
  EXPECT_EQ(help.exitCode, 0);
}

TEST_F(SynthCli, TheSpecularFinishIsSaidInSceneJson) {
  for (const bool specular : {false, true}) {
    const CommandResult run =
        runRig("synth --out " + out_.string() + " --size 16x32 --supersample 1 --style dark" +
               (specular ? " --specular" : ""));
    ASSERT_EQ(run.exitCode, 0) << run.stderrText;
    std::ifstream in(out_ / "scene.json");
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    EXPECT_NE(text.find(specular ? "\"specular\": true" : "\"specular\": false"),
              std::string::npos);
    fs::remove_all(out_);
  }
}

// Seed 1's classic room has a window, so it gets a sun; scene.json says whether it came
// through a tall window.
TEST_F(SynthCli, TheTallSunWindowIsSaidInSceneJson) {
  for (const bool tall : {false, true}) {
    const CommandResult run =
        runRig("synth --out " + out_.string() + " --seed 1 --size 16x32 --supersample 1 --sun" +
               (tall ? " --sun-tall-window" : ""));
    ASSERT_EQ(run.exitCode, 0) << run.stderrText;
    std::ifstream in(out_ / "scene.json");
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    EXPECT_NE(text.find(tall ? "\"tall_window\": true" : "\"tall_window\": false"),
              std::string::npos)
        << text.substr(0, 400);
    fs::remove_all(out_);
  }
}

}  // namespace
