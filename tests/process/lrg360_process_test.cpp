// `rig process` end to end on the lrg360 synthetic scenes (up.png + down.png, baseline 0.20 m,
// the shipped int8 net) against the scores of the paper's published results there
// (../shared/data/README.md): normals and refined reflectance, full and mid, on both scenes must
// beat the paper's. The bedroom's reflectance has done so since session 27's plane flattening
// (0.0173 / 0.0227 against 0.0178 / 0.0233, a margin of 2.6 %, room for floating-point
// differences between compilers and ISAs). Skips without ../shared/data.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>

#include "tests/support/rig_cli.h"

namespace {

namespace fs = std::filesystem;
using rig::testing::runRig;

struct Bounds {
  const char* scene;
  double normalFull, normalMid;  // the paper's, to beat
  double smseFull, smseMid;      // the paper's, to beat
};

void PrintTo(const Bounds& bounds, std::ostream* os) {
  *os << bounds.scene;
}

class Lrg360Process : public ::testing::TestWithParam<Bounds> {};

TEST_P(Lrg360Process, ScoresStayBelowTheirBounds) {
  const Bounds b = GetParam();
  const fs::path scene = fs::path(RIG_SHARED_DATA_DIR) / "lrg360" / "synthetic" / b.scene;
  if (!fs::exists(scene / "up.png")) GTEST_SKIP() << "no lrg360 data under " << scene;
  if (!fs::exists(rig::testing::rigBinary())) GTEST_SKIP() << "rig is not built";
  const fs::path out = fs::temp_directory_path() /
                       ("rig_lrg360_" + std::string(b.scene) + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  const auto run =
      runRig("process --quiet --top " + (scene / "up.png").string() + " --bottom " +
             (scene / "down.png").string() + " --baseline 0.2 --out " + (out / "result").string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const auto eval = runRig("eval --gt " + scene.string() + " --pred " + (out / "result").string() +
                           " --json " + (out / "eval.json").string());
  ASSERT_EQ(eval.exitCode, 0) << eval.output;
  std::ifstream in(out / "eval.json");
  const nlohmann::json e = nlohmann::json::parse(in);
  const double normalFull = e["normal"]["mae_deg"]["full"],
               normalMid = e["normal"]["mae_deg"]["mid"];
  const double smseFull = e["reflectance"]["refined"]["smse"]["full"];
  const double smseMid = e["reflectance"]["refined"]["smse"]["mid"];
  std::printf("%s: normal MAE %.2f / %.2f deg, refined sMSE %.4f / %.4f\n", b.scene, normalFull,
              normalMid, smseFull, smseMid);
  EXPECT_LT(normalFull, b.normalFull);
  EXPECT_LT(normalMid, b.normalMid);
  EXPECT_LT(smseFull, b.smseFull);
  EXPECT_LT(smseMid, b.smseMid);
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Lrg360Process,
                         ::testing::Values(Bounds{"bedroom", 12.69, 16.94, 0.0178, 0.0233},
                                           Bounds{"classroom", 14.20, 17.97, 0.0108, 0.0133}),
                         [](const ::testing::TestParamInfo<Bounds>& info) {
                           return std::string(info.param.scene);
                         });

}  // namespace
