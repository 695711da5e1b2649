// The C++ float path against PyTorch's outputs for the committed tiny models
// (tools/rnnet/make_golden.py): one net, and an ensemble of two reflectance decoders on its
// encoder whose reflectances the graph averages (tools/rnnet/merge_reflectance.py).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pipeline/core/error.h"
#include "pipeline/rnnet/model.h"
#include "tests/rnnet/test_support.h"

namespace rig::rnnet {
namespace {

nlohmann::json readGolden(const std::string& name) {
  std::ifstream in(test::dataDir() + "/" + name + "_golden.json");
  return nlohmann::json::parse(in);
}

void expectMatches(const Tensor& t, const nlohmann::json& golden, const char* what) {
  const auto index = golden.at("index").get<std::vector<size_t>>();
  const auto value = golden.at("value").get<std::vector<double>>();
  ASSERT_EQ(index.size(), value.size());
  double worst = 0;
  for (size_t i = 0; i < index.size(); ++i) {
    ASSERT_LT(index[i], t.f.size());
    worst = std::max(worst, std::fabs(t.f[index[i]] - value[i]));
  }
  EXPECT_LT(worst, 1e-4) << what << ": largest sampled difference from PyTorch";
  std::printf("%s: largest sampled difference %.3g\n", what, worst);
  double sum = 0, sumAbs = 0;
  for (float v : t.f) {
    sum += v;
    sumAbs += std::fabs(v);
  }
  const double pixels = static_cast<double>(t.f.size());
  EXPECT_NEAR(sum / pixels, golden.at("sum").get<double>() / pixels, 1e-5) << what;
  EXPECT_NEAR(sumAbs / pixels, golden.at("sum_abs").get<double>() / pixels, 1e-5) << what;
}

void expectFloatPathMatchesPyTorch(const std::string& name) {
  const nlohmann::json golden = readGolden(name);
  const Model model = Model::load(test::dataDir() + "/" + name + ".rnnet");
  ASSERT_FALSE(model.isInt8());
  const Tensor input = test::goldenInput(golden.at("height"), golden.at("width"));
  RunOptions options;
  options.threads = 1;
  const auto [reflectance, normal] = model.runTensor(input, options);
  ASSERT_EQ(reflectance.height, golden.at("height").get<int>());
  ASSERT_EQ(normal.channels, 3);
  expectMatches(reflectance, golden.at("reflectance"), "reflectance");
  expectMatches(normal, golden.at("normal"), "normal");
}

TEST(RnnetGolden, FloatPathMatchesPyTorch) { expectFloatPathMatchesPyTorch("tiny"); }

TEST(RnnetGolden, EnsembleFloatPathMatchesPyTorch) {
  const Model ensemble = Model::load(test::dataDir() + "/tiny_ensemble.rnnet");
  int sigmoids = 0;
  for (const Node& n : ensemble.graph().nodes) sigmoids += n.op == OpType::Sigmoid;
  EXPECT_EQ(sigmoids, 2);  // both members' reflectances, averaged after their sigmoids
  expectFloatPathMatchesPyTorch("tiny_ensemble");
}

TEST(RnnetGolden, ThreadCountDoesNotChangeTheFloatResult) {
  const Model model = Model::load(test::dataDir() + "/tiny.rnnet");
  const Tensor input = test::goldenInput(128, 256);
  RunOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const auto a = model.runTensor(input, one);
  const auto b = model.runTensor(input, three);
  EXPECT_EQ(a.first.f, b.first.f);
  EXPECT_EQ(a.second.f, b.second.f);
}

TEST(RnnetGolden, OutputsAreValidReflectanceAndFacingUnitNormals) {
  const Model model = Model::load(test::dataDir() + "/tiny.rnnet");
  const auto [reflectance, normal] = model.runTensor(test::goldenInput(128, 256), {});
  for (float v : reflectance.f) {
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
  }
  const double pi = 3.14159265358979323846;
  for (int y = 0; y < normal.height; y += 7)
    for (int x = 0; x < normal.width; x += 5) {
      const float* n = normal.f.data() + (static_cast<size_t>(y) * normal.width + x) * 3;
      ASSERT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-5);
      const double phi = pi * (y + 0.5) / normal.height - pi / 2;
      const double lambda = 2 * pi * (x + 0.5) / normal.width - pi;
      const double dot = n[0] * std::cos(phi) * std::sin(lambda) + n[1] * std::sin(phi) +
                         n[2] * std::cos(phi) * std::cos(lambda);
      ASSERT_LE(dot, 1e-6);
    }
}

TEST(RnnetGolden, RejectsInputsTheStridesCannotDivide) {
  const Model model = Model::load(test::dataDir() + "/tiny.rnnet");
  EXPECT_EQ(model.inputDivisor(), 128);
  EXPECT_THROW(model.runTensor(test::goldenInput(64, 128), {}), rig::Error);
  EXPECT_THROW(model.runTensor(test::goldenInput(128, 128), {}), rig::Error);
}

}  // namespace
}  // namespace rig::rnnet
