// rig process with the Manhattan normals and with known geometry, on a rendered room.
#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/process/process.h"
#include "tests/support/rendered_room.h"
#include "tools/eval/metrics.h"

namespace rig::process {
namespace {

class ProcessNormals : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { rendered_ = new test::RenderedRoom(5, 256, 128); }
  static void TearDownTestSuite() {
    delete rendered_;
    rendered_ = nullptr;
  }
  static Capture capture() { return rendered_->capture(); }
  static double normalError(const ProcessResult& result) {
    return eval::normalMaeDegrees(result.normal, room().top.normal, eval::Region::Full);
  }
  static const synth::SynthResult& room() { return rendered_->room(); }
  static test::RenderedRoom* rendered_;
};
test::RenderedRoom* ProcessNormals::rendered_ = nullptr;

TEST_F(ProcessNormals, ManhattanSnappingLowersTheStereoNormalError) {
  ProcessOptions options;
  options.manhattanNormals = false;
  const double plain = normalError(processCapture(capture(), nullptr, options));
  options.manhattanNormals = true;
  const ProcessResult snapped = processCapture(capture(), nullptr, options);
  EXPECT_LT(normalError(snapped), 0.8 * plain) << "without snapping " << plain;
  EXPECT_GT(snapped.manhattanShare, 0.5);
}

TEST_F(ProcessNormals, KnownGeometryReplacesTheEstimates) {
  Capture c = capture();
  c.depth = room().top.depth.clone();
  c.normal = room().top.normal.clone();
  const ProcessResult result = processCapture(c, nullptr, ProcessOptions{});
  EXPECT_EQ(cv::norm(result.depth.depth, room().top.depth, cv::NORM_INF), 0.0);
  EXPECT_LT(normalError(result), 1e-3);
  EXPECT_EQ(result.normalSource, "given");
  c.depth = cv::Mat(64, 128, CV_32F, cv::Scalar(1.f));
  EXPECT_THROW(processCapture(c, nullptr, ProcessOptions{}), Error);
}

}  // namespace
}  // namespace rig::process
