// The int8 model made by the quantizer: bit-exact across kernels and threads, stable through
// the model file, and close to the float model (tolerances documented in pipeline/rnnet/README.md).
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/rnnet/model.h"
#include "pipeline/rnnet/quantize.h"
#include "tests/rnnet/test_support.h"

namespace rig::rnnet {
namespace {

struct Difference {
  double normalDegrees = 0;      // mean angle between int8 and float normals
  double reflectanceRelMse = 0;  // mean((r8 - rf)^2) / mean(rf^2)
};

Difference compare(const std::pair<Tensor, Tensor>& q, const std::pair<Tensor, Tensor>& f) {
  Difference d;
  double se = 0, ref = 0, angle = 0;
  for (size_t i = 0; i < f.first.f.size(); ++i) {
    se += (q.first.f[i] - f.first.f[i]) * (q.first.f[i] - f.first.f[i]);
    ref += f.first.f[i] * f.first.f[i];
  }
  const size_t pixels = f.second.f.size() / 3;
  for (size_t p = 0; p < pixels; ++p) {
    const float* a = q.second.f.data() + 3 * p;
    const float* b = f.second.f.data() + 3 * p;
    const double dot =
        std::clamp(double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2], -1.0, 1.0);
    angle += std::acos(dot) * 180.0 / 3.14159265358979323846;
  }
  d.normalDegrees = angle / pixels;
  d.reflectanceRelMse = se / ref;
  return d;
}

// A second calibration image: the golden pattern shifted and with nearer depth.
Tensor variant(const Tensor& t) {
  Tensor v = t;
  for (size_t i = 0; i < v.f.size(); i += 4) {
    v.f[i] = 1.0f - v.f[i];
    v.f[i + 3] *= 0.6f;
  }
  return v;
}

class QuantizeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    floatModel_ = new Model(Model::load(test::dataDir() + "/tiny.rnnet"));
    const Tensor input = test::goldenInput(128, 256);
    int8Model_ =
        new Model(Model::fromGraph(quantizeGraph(*floatModel_, {input, variant(input)}, 2)));
  }
  static void TearDownTestSuite() {
    delete floatModel_;
    delete int8Model_;
  }
  static Model* floatModel_;
  static Model* int8Model_;
};
Model* QuantizeTest::floatModel_ = nullptr;
Model* QuantizeTest::int8Model_ = nullptr;

TEST(QuantizeParams, CoverTheRangeAndZero) {
  const QuantParams relu = chooseQuantParams(0.0f, 2.55f);
  EXPECT_EQ(relu.zeroPoint, 0);
  EXPECT_NEAR(relu.scale, 0.01f, 1e-7);
  const QuantParams mixed = chooseQuantParams(-1.0f, 3.0f);
  EXPECT_NEAR(mixed.scale * (0 - mixed.zeroPoint), -1.0f, mixed.scale);
  EXPECT_NEAR(mixed.scale * (255 - mixed.zeroPoint), 3.0f, mixed.scale);
  EXPECT_EQ(chooseQuantParams(0.5f, 2.0f).zeroPoint, 0);  // zero is always representable
  EXPECT_GT(chooseQuantParams(0.0f, 0.0f).scale, 0.0f);
}

TEST_F(QuantizeTest, GraphIsInt8InsideTheNetsAndFloatOutside) {
  const Graph& g = int8Model_->graph();
  ASSERT_TRUE(g.isInt8());
  int quantizeNodes = 0, int8Convs = 0, floatHeads = 0;
  for (const Node& n : g.nodes) {
    if (n.op == OpType::Quantize) ++quantizeNodes;
    if (n.op == OpType::Conv) {
      EXPECT_TRUE(n.quantized);
      (n.floatOutput ? floatHeads : int8Convs)++;
      for (int8_t w : n.qweight) EXPECT_GE(w, -127);
    }
  }
  EXPECT_EQ(quantizeNodes, 2);  // the full-size and the quarter-size net inputs
  EXPECT_EQ(floatHeads, 4);     // reflectance and normal heads of both nets
  EXPECT_GT(int8Convs, 20);
}

TEST_F(QuantizeTest, AllKernelsAndThreadCountsGiveIdenticalResults) {
  const Tensor input = test::goldenInput(128, 256);
  RunOptions reference;
  reference.kernel = KernelChoice::Scalar;
  const auto expected = int8Model_->runTensor(input, reference);
  for (const Int8Kernel* kernel : availableKernels()) {
    for (int threads : {1, 2, 3}) {
      RunOptions options;
      options.threads = threads;
      options.kernel = parseKernelChoice(kernel->name);
      const auto got = int8Model_->runTensor(input, options);
      EXPECT_EQ(got.first.f, expected.first.f) << kernel->name << " threads " << threads;
      EXPECT_EQ(got.second.f, expected.second.f) << kernel->name << " threads " << threads;
    }
  }
}

TEST_F(QuantizeTest, Int8ModelSurvivesTheModelFile) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("rnnet_int8_" + std::to_string(::getpid()) + ".rnnet"))
                               .string();
  int8Model_->save(path);
  const Model loaded = Model::load(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(loaded.isInt8());
  const Tensor input = test::goldenInput(128, 256);
  EXPECT_EQ(loaded.runTensor(input, {}).second.f, int8Model_->runTensor(input, {}).second.f);
}

TEST_F(QuantizeTest, Int8StaysCloseToFloat) {
  // Random tiny weights are a harsh case (no training to make ranges benign); the tolerances
  // here are the measured errors (1.66 deg, 2e-5) with about 2x headroom (README, "Quantization
  // error").
  const Tensor input = test::goldenInput(128, 256);
  const Difference d = compare(int8Model_->runTensor(input, {}), floatModel_->runTensor(input, {}));
  std::printf(
      "int8 vs float (tiny random net, golden input): normal %.3f deg, reflectance rel. MSE %.5f\n",
      d.normalDegrees, d.reflectanceRelMse);
  EXPECT_LT(d.normalDegrees, 3.5);
  EXPECT_LT(d.reflectanceRelMse, 1e-4);
  // Quantization does change something: the int8 model is not secretly running float.
  EXPECT_GT(d.reflectanceRelMse, 0.0);
}

TEST(QuantizeEnsemble, DecodersAreInt8AndTheirMeanStaysFloatAndClose) {
  // tools/rnnet/merge_reflectance.py's nets: several reflectance decoders per net, averaged
  // after their sigmoids by a 1x1 convolution outside both nets.
  const Model floatModel = Model::load(test::dataDir() + "/tiny_ensemble.rnnet");
  const Tensor input = test::goldenInput(128, 256);
  const Model int8Model = Model::fromGraph(quantizeGraph(floatModel, {input, variant(input)}, 2));
  int floatHeads = 0, floatConvs = 0;
  for (const Node& n : int8Model.graph().nodes) {
    if (n.op != OpType::Conv) continue;
    if (!n.quantized) ++floatConvs;
    if (n.quantized && n.floatOutput) ++floatHeads;
  }
  EXPECT_EQ(floatHeads, 6);  // two reflectance heads and a normal head in each net
  EXPECT_TRUE(int8Model.isInt8());
  EXPECT_EQ(floatConvs, 1);  // the mean
  const Difference d = compare(int8Model.runTensor(input, {}), floatModel.runTensor(input, {}));
  std::printf("int8 vs float (tiny random ensemble): normal %.3f deg, reflectance rel. MSE %.5f\n",
              d.normalDegrees, d.reflectanceRelMse);
  EXPECT_LT(d.normalDegrees, 3.5);
  EXPECT_LT(d.reflectanceRelMse, 1e-4);
  EXPECT_GT(d.reflectanceRelMse, 0.0);
}

// The golden input with the right half of the panorama 30 m away: what our stereo depth gives
// behind glossy black surfaces (pipeline/rnnet/quantize.h), far beyond the calibration rooms.
Tensor withFarDepth(const Tensor& t) {
  Tensor far = t;
  for (int y = 0; y < far.height; ++y)
    for (int x = far.width / 2; x < far.width; ++x)
      far.f[(static_cast<size_t>(y) * far.width + x) * 4 + 3] = 30.0f;
  return far;
}

double maxAbsDifference(const std::vector<float>& a, const std::vector<float>& b) {
  double largest = 0;
  for (size_t i = 0; i < a.size(); ++i)
    largest = std::max(largest, static_cast<double>(std::fabs(a[i] - b[i])));
  return largest;
}

TEST_F(QuantizeTest, RescaledInputChannelsComputeTheSameFloatNetwork) {
  const Graph rescaled = rescaleInputChannels(floatModel_->graph(), {1.0f, 0.5f, 1.0f, 0.2f});
  const Model model = Model::fromGraph(rescaled);
  const Tensor input = withFarDepth(test::goldenInput(128, 256));
  const auto got = model.runTensor(input, {});
  const auto expected = floatModel_->runTensor(input, {});
  EXPECT_LT(maxAbsDifference(got.first.f, expected.first.f), 1e-4);
  EXPECT_LT(maxAbsDifference(got.second.f, expected.second.f), 1e-4);
  // And the rescaling did reach the graph: the input normalisation's depth factor moved.
  const auto isNorm = [](const Node& n) { return n.op == OpType::InputNorm; };
  const Node& before =
      *std::find_if(floatModel_->graph().nodes.begin(), floatModel_->graph().nodes.end(), isNorm);
  const Node& after = *std::find_if(rescaled.nodes.begin(), rescaled.nodes.end(), isNorm);
  EXPECT_FLOAT_EQ(after.scale[3], 0.2f * before.scale[3]);
  EXPECT_FLOAT_EQ(after.shift[3], 0.2f * before.shift[3]);
}

TEST_F(QuantizeTest, DepthMaxKeepsFarDepthInTheInt8Input) {
  // Calibrated on near rooms only (depth <= 3.5 m), int8 clips the 30 m half; with
  // depthMax = 40 it represents it, and lands nearer the float result there. Measured: 30.9 deg
  // and 0.044 clipped, 10.4 deg and 0.019 kept (the layers after the first still saw only near
  // rooms in calibration, so some error stays).
  const Tensor calibration = test::goldenInput(128, 256);
  const Tensor far = withFarDepth(calibration);
  QuantizeOptions wide;
  wide.threads = 2;
  wide.depthMax = 40.0f;
  const Model clipped = Model::fromGraph(quantizeGraph(*floatModel_, {calibration}, 2));
  const Model kept = Model::fromGraph(quantizeGraph(*floatModel_, {calibration}, wide));
  const auto expected = floatModel_->runTensor(far, {});
  const Difference clippedError = compare(clipped.runTensor(far, {}), expected);
  const Difference keptError = compare(kept.runTensor(far, {}), expected);
  std::printf("30 m depth, int8 vs float: clipped %.3f deg / %.5f, depthMax 40: %.3f deg / %.5f\n",
              clippedError.normalDegrees, clippedError.reflectanceRelMse, keptError.normalDegrees,
              keptError.reflectanceRelMse);
  EXPECT_LT(keptError.normalDegrees, 0.5 * clippedError.normalDegrees);
  EXPECT_LT(keptError.reflectanceRelMse, 0.5 * clippedError.reflectanceRelMse);
}

TEST_F(QuantizeTest, DepthMaxWithinTheCalibratedRangeChangesNothing) {
  const Tensor input = test::goldenInput(128, 256);
  QuantizeOptions nearOnly;
  nearOnly.depthMax = 1.0f;  // nearer than the calibration's own depths
  const Graph a = quantizeGraph(*floatModel_, {input, variant(input)}, nearOnly);
  const Graph b = quantizeGraph(*floatModel_, {input, variant(input)}, 1);
  EXPECT_EQ(Model::fromGraph(a).runTensor(input, {}).first.f,
            Model::fromGraph(b).runTensor(input, {}).first.f);
}

TEST(QuantizeRescale, RejectsWrongScales) {
  const Model floatModel = Model::load(test::dataDir() + "/tiny.rnnet");
  EXPECT_THROW(rescaleInputChannels(floatModel.graph(), {1.0f, 1.0f}), Error);
  EXPECT_THROW(rescaleInputChannels(floatModel.graph(), {1.0f, 1.0f, 1.0f, 0.0f}), Error);
}

TEST_F(QuantizeTest, Int8StaysCloseToFloatOnARealScene) {
  // lrg360 bedroom (RGB + ground-truth depth) at 128 x 256; calibration did not see it.
  // Measured 1.29 deg and 1e-5; the same tolerances as the golden input.
  const std::string dir = std::string(RIG_SHARED_DATA_DIR) + "/lrg360/synthetic/bedroom";
  if (!std::filesystem::exists(dir + "/up.png")) GTEST_SKIP() << "no lrg360 data under " << dir;
  cv::Mat rgb, depth;
  cv::resize(readLinearRgb(dir + "/up.png"), rgb, cv::Size(256, 128), 0, 0, cv::INTER_AREA);
  cv::resize(readExr(dir + "/depth_gt.exr"), depth, cv::Size(256, 128), 0, 0, cv::INTER_AREA);
  const Tensor input = makeInputTensor(rgb, depth);
  const Difference d = compare(int8Model_->runTensor(input, {}), floatModel_->runTensor(input, {}));
  std::printf(
      "int8 vs float (tiny random net, lrg360 bedroom): normal %.3f deg, reflectance rel. MSE "
      "%.5f\n",
      d.normalDegrees, d.reflectanceRelMse);
  EXPECT_LT(d.normalDegrees, 3.5);
  EXPECT_LT(d.reflectanceRelMse, 1e-4);
}

}  // namespace
}  // namespace rig::rnnet
