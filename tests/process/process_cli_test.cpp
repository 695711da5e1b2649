// Tests of the `rig process` command line: a complete, verifiable results folder or nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/checksum.h"
#include "pipeline/core/image_io.h"
#include "pipeline/process/process.h"
#include "tests/support/rig_cli.h"

namespace {

namespace fs = std::filesystem;
using rig::testing::lineCount;
using rig::testing::runRig;

class ProcessCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("rig_process_cli_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    const auto synth = runRig("synth --seed 4 --size 128x256 --out " + (root_ / "room").string());
    ASSERT_EQ(synth.exitCode, 0) << synth.output;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  void SetUp() override {
    if (!fs::exists(rig::testing::rigBinary())) GTEST_SKIP() << "rig is not built";
  }
  static std::string room(const std::string& name) { return (root_ / "room" / name).string(); }
  static std::string pairArgs() {
    return "--top " + room("top.png") + " --bottom " + room("bottom.png") + " --baseline 0.2";
  }
  static fs::path root_;
};
fs::path ProcessCli::root_;

TEST_F(ProcessCli, WritesACompleteFolderWhoseChecksumsVerify) {
  const fs::path out = root_ / "result";
  const auto run = runRig("process " + pairArgs() + " --hdr " + room("top.exr") +
                          " --model none --out " + out.string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_NE(run.output.find("[1/6] depth"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  std::ifstream in(out / "manifest.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  for (const char* name :
       {"depth.exr", "depth.png", "confidence.exr", "points.ply", "normal.exr", "normal.png",
        "reflectance.exr", "reflectance.png", "reflectance_refined.exr", "reflectance_refined.png",
        "shading.exr", "shading.png", "preview.png", "light_0.exr", "insert_0.png"}) {
    ASSERT_TRUE(manifest["files"].contains(name)) << name;
    EXPECT_EQ(manifest["files"][name].get<std::string>(), rig::sha256OfFile((out / name).string()))
        << name;
  }
  EXPECT_EQ(manifest["inputs"]["top"]["sha256"].get<std::string>(),
            rig::sha256OfFile(room("top.png")));
  EXPECT_GT(manifest["quality"]["depth_valid_share"].get<double>(), 0.9);
  // The refinement's data term leaves out only the lamps (far above the median), not the room.
  EXPECT_GT(manifest["quality"]["refine_data_share"].get<double>(), 0.9);
  EXPECT_LT(manifest["quality"]["refine_data_share"].get<double>(), 1.0);
  EXPECT_GT(manifest["seconds"]["total"].get<double>(), 0.0);
  EXPECT_EQ(rig::readExr((out / "depth.exr").string()).size(), cv::Size(256, 128));

  // A second run into the same folder is refused unless asked to overwrite.
  const auto again =
      runRig("process " + pairArgs() + " --model none --quiet --out " + out.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(again, 1, "already exists"));
  const auto overwrite =
      runRig("process " + pairArgs() + " --model none --quiet --overwrite --out " + out.string());
  EXPECT_EQ(overwrite.exitCode, 0) << overwrite.output;
  EXPECT_EQ(lineCount(overwrite.output), 1u) << "--quiet prints only the result line";

  // --overwrite replaces an earlier result, not any folder a mistyped --out names.
  const fs::path notes = root_ / "notes";
  fs::create_directories(notes);
  std::ofstream(notes / "todo.txt") << "keep me\n";
  const auto refused =
      runRig("process " + pairArgs() + " --model none --quiet --overwrite --out " + notes.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(refused, 1, "no manifest.json")) << refused.output;
  EXPECT_TRUE(fs::exists(notes / "todo.txt"));
}

// A result records every input file that changed it, with its checksum.
TEST_F(ProcessCli, TheManifestListsEveryInputFile) {
  const fs::path out = root_ / "with_depth";
  const auto run = runRig("process " + pairArgs() + " --model none --quiet --depth " +
                          room("depth.exr") + " --out " + out.string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  std::ifstream in(out / "manifest.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  ASSERT_TRUE(manifest["inputs"].contains("depth")) << manifest["inputs"].dump();
  EXPECT_EQ(manifest["inputs"]["depth"]["sha256"].get<std::string>(),
            rig::sha256OfFile(room("depth.exr")));
  EXPECT_FALSE(manifest["inputs"].contains("calib"));
}

TEST_F(ProcessCli, TheMirroredNetRunIsOnByDefaultRecordedAndChangesTheReflectance) {
  std::map<std::string, cv::Mat> reflectance;
  for (const std::string mode : {"default", "off"}) {
    const fs::path out = root_ / ("mirror_" + mode);
    const std::string flag = mode == "default" ? "" : " --net-mirror off";
    const auto run = runRig("process " + pairArgs() + flag + " --quiet --out " + out.string());
    ASSERT_EQ(run.exitCode, 0) << run.output;
    std::ifstream in(out / "manifest.json");
    const nlohmann::json manifest = nlohmann::json::parse(in);
    EXPECT_EQ(manifest["parameters"]["net"]["mirror"].get<bool>(), mode == "default");
    // The refinement's default: floors' light above 1.5x its start leaves the data term.
    EXPECT_NEAR(manifest["parameters"]["refine"]["unexplained_clip"].get<double>(), 1.5, 1e-6);
    EXPECT_EQ(manifest["parameters"]["refine"]["unexplained_on"].get<std::string>(), "floors");
    // The command line's defaults (shown by --help) are the pipeline's own weights.
    const rig::refine::RefineOptions pipeline = rig::process::pipelineRefineOptions();
    EXPECT_EQ(manifest["parameters"]["refine"]["pull"].get<double>(), pipeline.pull);
    EXPECT_EQ(manifest["parameters"]["refine"]["lambda_reflectance"].get<double>(),
              pipeline.lambdaReflectance);
    EXPECT_EQ(manifest["parameters"]["refine"]["lambda_shading"].get<double>(),
              pipeline.lambdaShading);
    reflectance[mode] = rig::readExr((out / "reflectance.exr").string());
  }
  ASSERT_EQ(reflectance["default"].size(), reflectance["off"].size());
  const double meanChange = cv::norm(reflectance["default"], reflectance["off"], cv::NORM_L1) /
                            reflectance["off"].total() / 3;
  EXPECT_GT(meanChange, 1e-4) << "the mirrored run was not used";
  EXPECT_LT(meanChange, 0.1) << "the average is far from a single run";
}

// The gloss correction is on by default (auto, with our matcher): its factor map is written and
// listed, its time and quality indicators recorded; `--gloss-correction off`, and auto on the
// sgbm matcher's depth, leave all of that out, while `on` (or a known depth) runs it there too;
// another word is refused in one line.
TEST_F(ProcessCli, GlossCorrectionIsOnByDefaultAndOffLeavesNoTrace) {
  struct Case {
    std::string name, flags, mode;
    bool on;
  };
  const Case cases[] = {
      {"default", "", "auto", true},
      {"off", " --gloss-correction off", "off", false},
      {"sgbm", " --matcher sgbm", "auto", false},
      {"sgbm_on", " --matcher sgbm --gloss-correction on", "on", true},
      // A known depth replaces sgbm's, and auto runs the correction on it.
      {"sgbm_depth", " --matcher sgbm --depth " + room("depth.exr"), "auto", true}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path out = root_ / ("gloss_" + c.name);
    const auto run = runRig("process " + pairArgs() + c.flags + " --quiet --out " + out.string());
    ASSERT_EQ(run.exitCode, 0) << run.output;
    const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(out / "manifest.json"));
    EXPECT_EQ(manifest["parameters"]["gloss_correction"].get<bool>(), c.on);
    EXPECT_EQ(manifest["parameters"]["gloss_correction_mode"].get<std::string>(), c.mode);
    EXPECT_EQ(manifest["parameters"]["gloss_weights"].get<std::string>(), "gloss-corrector-s24.pt");
    EXPECT_EQ(fs::exists(out / "gloss_factor.exr"), c.on);
    EXPECT_EQ(manifest["files"].contains("gloss_factor.exr"), c.on);
    EXPECT_EQ(manifest["seconds"].contains("gloss"), c.on);
    EXPECT_EQ(manifest["quality"].contains("gloss_darkened_share"), c.on);
    if (c.on) {
      const cv::Mat factor = rig::readExr((out / "gloss_factor.exr").string());
      EXPECT_EQ(factor.size(), rig::readExr((out / "depth.exr").string()).size());
      EXPECT_TRUE(cv::checkRange(factor, true, nullptr, 1e-3, 1e3)) << "not a positive factor";
    }
  }
  const auto bad = runRig("process " + pairArgs() + " --gloss-correction maybe --quiet --out " +
                          (root_ / "gloss_bad").string());
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.output.find("--gloss-correction: 'maybe' is not auto, on or off"),
            std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(root_ / "gloss_bad"));
}

// The shading's occlusion sheet is off by default and recorded; --occlusion-sheet N closes the
// depth's occlusion edges of the light with N lights each (counted in the manifest), which
// changes the initial shading; a count out of range is refused in one line.
TEST_F(ProcessCli, OcclusionSheetIsOffByDefaultRecordedAndChangesTheShading) {
  std::map<int, cv::Mat> shading;
  for (const int lights : {0, 4}) {
    SCOPED_TRACE(lights);
    const fs::path out = root_ / ("sheet_" + std::to_string(lights));
    const std::string flags = lights == 0 ? "" : " --occlusion-sheet " + std::to_string(lights);
    const auto run = runRig("process " + pairArgs() + flags + " --quiet --out " + out.string());
    ASSERT_EQ(run.exitCode, 0) << run.output;
    const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(out / "manifest.json"));
    EXPECT_EQ(manifest["parameters"]["shading"]["occlusion_sheet_lights"].get<int>(), lights);
    const int sheetLights = manifest["quality"]["shading_sheet_lights"].get<int>();
    if (lights == 0) {
      EXPECT_EQ(sheetLights, 0);
    } else {
      EXPECT_GT(sheetLights, 0) << "the room has depth steps (furniture, grazing floors)";
    }
    shading[lights] = rig::readExr((out / "shading_initial.exr").string());
  }
  cv::Mat difference;
  cv::absdiff(shading[0], shading[4], difference);
  EXPECT_GT(cv::mean(difference)[0], 1e-4) << "the sheet did not reach the shading";
  const auto bad = runRig("process " + pairArgs() + " --occlusion-sheet 17 --quiet --out " +
                          (root_ / "sheet_bad").string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(bad, 2, "--occlusion-sheet"));
  EXPECT_FALSE(fs::exists(root_ / "sheet_bad"));
}

// The plane flattening is on by default: it writes its factor and records its settings and
// planes, `--plane-flattening off` leaves all of that out; it moves the refined reflectance's slow
// variation into the shading, so their product stays the image the refinement explained; a bad word
// or sigma is refused in one line.
TEST_F(ProcessCli, PlaneFlatteningMovesSlowVariationIntoTheShading) {
  std::map<std::string, cv::Mat> reflectance, shading;
  for (const std::string mode : {"on", "off"}) {
    SCOPED_TRACE(mode);
    const fs::path out = root_ / ("flatten_" + mode);
    const std::string flags = mode == "on" ? "" : " --plane-flattening off";
    const auto run = runRig("process " + pairArgs() + flags + " --quiet --out " + out.string());
    ASSERT_EQ(run.exitCode, 0) << run.output;
    const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(out / "manifest.json"));
    const bool on = mode == "on";
    EXPECT_EQ(manifest["parameters"]["plane_flattening"]["on"].get<bool>(), on);
    EXPECT_EQ(manifest["parameters"]["plane_flattening"]["sigma_px_at_512"].get<double>(), 8.0);
    EXPECT_EQ(fs::exists(out / "plane_flattening.exr"), on);
    EXPECT_EQ(manifest["files"].contains("plane_flattening.exr"), on);
    EXPECT_EQ(manifest["seconds"].contains("flatten"), on);
    if (on) {
      EXPECT_GE(manifest["quality"]["flattened_planes"].get<int>(), 3) << "floor, ceiling, walls";
      EXPECT_GT(manifest["quality"]["flattened_share"].get<double>(), 0.3);
    }
    reflectance[mode] = rig::readExr((out / "reflectance_refined.exr").string());
    shading[mode] = rig::readExr((out / "shading.exr").string());
  }
  int moved = 0, kept = 0, unclipped = 0;
  for (int v = 0; v < reflectance["on"].rows; ++v) {
    for (int u = 0; u < reflectance["on"].cols; ++u) {
      const float on = reflectance["on"].at<cv::Vec3f>(v, u)[1];
      const float off = reflectance["off"].at<cv::Vec3f>(v, u)[1];
      if (off <= 1e-4f) continue;
      ++unclipped;
      if (std::abs(on / off - 1) > 0.01f) ++moved;
      const double productOn = on * shading["on"].at<cv::Vec3f>(v, u)[1];
      const double productOff = off * shading["off"].at<cv::Vec3f>(v, u)[1];
      if (std::abs(productOn - productOff) <= 1e-4 + 1e-3 * std::abs(productOff)) ++kept;
    }
  }
  EXPECT_GT(moved, unclipped / 10) << "the flattening changed too little";
  EXPECT_GT(kept, unclipped * 999 / 1000) << "reflectance x shading was not kept";
  const auto bad = runRig("process " + pairArgs() + " --plane-flattening maybe --quiet --out " +
                          (root_ / "flatten_bad").string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(bad, 2, "--plane-flattening"));
  EXPECT_FALSE(fs::exists(root_ / "flatten_bad"));
  const auto badSigma = runRig("process " + pairArgs() + " --flatten-sigma 0 --quiet --out " +
                               (root_ / "flatten_bad").string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(badSigma, 2, "--flatten-sigma"));
  EXPECT_FALSE(fs::exists(root_ / "flatten_bad"));
  const auto badEdge = runRig("process " + pairArgs() + " --flatten-edge -1 --quiet --out " +
                              (root_ / "flatten_bad").string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(badEdge, 2, "--flatten-edge: '-1'"));
  EXPECT_FALSE(fs::exists(root_ / "flatten_bad"));
  // Other settings reach the manifest.
  const fs::path other = root_ / "flatten_other";
  const auto run = runRig("process " + pairArgs() + " --flatten-sigma 12 --flatten-edge 0.2" +
                          " --quiet --out " + other.string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(other / "manifest.json"));
  EXPECT_EQ(manifest["parameters"]["plane_flattening"]["sigma_px_at_512"].get<double>(), 12.0);
  EXPECT_EQ(manifest["parameters"]["plane_flattening"]["edge_log"].get<double>(), 0.2);
  EXPECT_TRUE(manifest["parameters"]["plane_flattening"]["feather"].get<bool>());
}

// With the net run reduced (here 128 rows of a 256-row room), the image's detail goes back into
// its enlarged reflectance by default (--net-detail 1): manifest.json records it, and the coarse
// reflectance has more fine structure than the plain enlargement (--net-detail 0).
TEST_F(ProcessCli, ImageDetailIsOnByDefaultRecordedAndSharpensTheReflectance) {
  const fs::path bigRoom = root_ / "room256";
  const auto synth =
      runRig("synth --seed 4 --size 256x512 --supersample 1 --out " + bigRoom.string());
  ASSERT_EQ(synth.exitCode, 0) << synth.output;
  const auto fineStructure = [](const cv::Mat& reflectance) {
    cv::Mat grey, blurred;
    cv::cvtColor(reflectance, grey, cv::COLOR_BGR2GRAY);
    cv::GaussianBlur(grey, blurred, cv::Size(5, 5), 0);
    return cv::norm(grey, blurred, cv::NORM_L1) / grey.total();
  };
  std::map<std::string, double> structure;
  for (const std::string mode : {"default", "0"}) {
    const fs::path out = root_ / ("detail_" + mode);
    const std::string flag = mode == "default" ? "" : " --net-detail 0";
    const auto run = runRig("process --top " + (bigRoom / "top.png").string() + " --bottom " +
                            (bigRoom / "bottom.png").string() +
                            " --baseline 0.2 --net-height 128 --net-mirror off --quiet" + flag +
                            " --out " + out.string());
    ASSERT_EQ(run.exitCode, 0) << run.output;
    std::ifstream in(out / "manifest.json");
    const nlohmann::json manifest = nlohmann::json::parse(in);
    EXPECT_EQ(manifest["parameters"]["net"]["detail"].get<double>(), mode == "default" ? 1.0 : 0.0);
    structure[mode] = fineStructure(rig::readExr((out / "reflectance.exr").string()));
  }
  std::printf("fine structure of the coarse reflectance: %.5f with detail, %.5f without\n",
              structure["default"], structure["0"]);
  EXPECT_GT(structure["default"], 1.3 * structure["0"])
      << "fine structure " << structure["default"] << " vs " << structure["0"];
  const auto refused = runRig("process " + pairArgs() + " --net-detail -1 --quiet --out " +
                              (root_ / "detail_bad").string());
  EXPECT_NE(refused.exitCode, 0);
  EXPECT_NE(refused.output.find("--net-detail"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(root_ / "detail_bad"));
}

// --refine-unexplained takes pixels out of the refinement's data term (with the net's start;
// without a model the start explains the image exactly); restricted to the floors
// it takes fewer. manifest.json records both settings and the share kept.
TEST_F(ProcessCli, UnexplainedLightClipIsRecordedAndFloorsOnlyKeepsMore) {
  const auto share = [&](const std::string& extra, const std::string& name) {
    const fs::path out = root_ / name;
    const auto run = runRig("process " + pairArgs() + " --net-mirror off --quiet" + extra +
                            " --out " + out.string());
    EXPECT_EQ(run.exitCode, 0) << run.output;
    std::ifstream in(out / "manifest.json");
    const nlohmann::json manifest = nlohmann::json::parse(in);
    return std::make_pair(manifest["quality"]["refine_data_share"].get<double>(),
                          manifest["parameters"]["refine"]);
  };
  const auto [off, offParameters] = share(" --refine-unexplained 0", "clip_off");
  const auto [all, allParameters] =
      share(" --refine-unexplained 1.1 --refine-unexplained-on all", "clip_all");
  const auto [floors, floorParameters] = share(" --refine-unexplained 1.1", "clip_floors");
  EXPECT_LT(all, floors);
  EXPECT_LT(floors, off);
  EXPECT_EQ(offParameters["unexplained_clip"].get<double>(), 0.0);
  EXPECT_NEAR(allParameters["unexplained_clip"].get<double>(), 1.1, 1e-6);
  EXPECT_EQ(allParameters["unexplained_on"].get<std::string>(), "all");
  EXPECT_EQ(floorParameters["unexplained_on"].get<std::string>(), "floors");
}

TEST_F(ProcessCli, BadInputGivesOneLineAndNoFolder) {
  const fs::path out = root_ / "bad";
  // Bottom of another size.
  cv::Mat small(64, 128, CV_8UC3, cv::Scalar::all(90));
  const std::string smallPath = (root_ / "small.png").string();
  rig::writePng(smallPath, small);
  auto run = runRig("process --top " + room("top.png") + " --bottom " + smallPath +
                    " --baseline 0.2 --model none --out " + out.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "small.png"));
  // A bad number, a missing file, a model file that does not load.
  run = runRig("process " + pairArgs() + " --baseline -1 --model none --out " + out.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 2, "--baseline"));
  run = runRig("process " + pairArgs() + " --net-mirror maybe --out " + out.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 2, "--net-mirror"));
  run = runRig("process " + pairArgs() + " --refine-unexplained 0.5 --out " + out.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 2, "--refine-unexplained"));
  run = runRig("process " + pairArgs() +
               " --refine-unexplained 2 --refine-unexplained-on walls --out " + out.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 2, "walls"));
  run = runRig("process " + pairArgs() + " --floor-reflection -1 --out " + out.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 2, "--floor-reflection"));
  run = runRig("process " + pairArgs() + " --floor-reflection 1 --floor-reflection-for net --out " +
               out.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 2, "--floor-reflection-for"));
  run = runRig("process --top " + room("nope.png") + " --bottom " + room("bottom.png") +
               " --baseline 0.2 --model none --out " + out.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "nope.png"));
  run =
      runRig("process " + pairArgs() + " --model " + room("scene.json") + " --out " + out.string());
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "scene.json"));
  // An output folder that cannot be created.
  run = runRig("process " + pairArgs() + " --model none --quiet --out /proc/rig-results");
  EXPECT_TRUE(rig::testing::isOneLineRefusal(run, 1, "/proc/rig-results"));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

}  // namespace
