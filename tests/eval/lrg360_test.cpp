// Scores the paper's published lrg360 results and checks them against the data README's table.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>

#include "tools/eval/evaluate.h"
#include "tools/eval/layout.h"

namespace rig::eval {
namespace {

struct PaperScores {
  const char* scene;
  double normalFull, normalMid;    // degrees, printed to 0.1
  double refinedFull, refinedMid;  // sMSE, printed to 1e-4
  double coarseFull;
};

// ../shared/data/README.md, "Scores of the paper's published results under our metrics".
constexpr PaperScores kReadme[] = {
    {"bedroom", 12.7, 16.9, 0.0178, 0.0233, 0.0179},
    {"classroom", 14.2, 18.0, 0.0108, 0.0133, 0.0125},
};

// Names the scene in test listings instead of dumping the struct's bytes.
void PrintTo(const PaperScores& scores, std::ostream* out) {
  *out << scores.scene;
}

class Lrg360 : public ::testing::TestWithParam<PaperScores> {};

TEST_P(Lrg360, PaperResultsScoreAsTheDataReadmeSays) {
  const PaperScores& expected = GetParam();
  const std::string dir = std::string(RIG_SHARED_DATA_DIR) + "/lrg360/synthetic/" + expected.scene;
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  EvalSources sources;
  sources.gtDir = dir;
  sources.predDir = dir;
  const EvalReport report = evaluate(discoverFiles(sources));
  ASSERT_TRUE(report.normalMae);
  EXPECT_NEAR(report.normalMae->full, expected.normalFull, 0.05);
  EXPECT_NEAR(report.normalMae->mid, expected.normalMid, 0.05);
  ASSERT_EQ(report.reflectance.size(), 2u);
  ASSERT_EQ(report.reflectance[0].name, "refined");
  ASSERT_EQ(report.reflectance[1].name, "coarse");
  EXPECT_NEAR(report.reflectance[0].smse.full, expected.refinedFull, 0.0003);
  EXPECT_NEAR(report.reflectance[0].smse.mid, expected.refinedMid, 0.0003);
  EXPECT_NEAR(report.reflectance[1].smse.full, expected.coarseFull, 0.0003);
  EXPECT_FALSE(report.depth);  // the paper publishes no depth
}

INSTANTIATE_TEST_SUITE_P(Scenes, Lrg360, ::testing::ValuesIn(kReadme),
                         [](const auto& info) { return std::string(info.param.scene); });

}  // namespace
}  // namespace rig::eval
