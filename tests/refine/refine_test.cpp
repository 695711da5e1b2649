// The refinement lowers its energy monotonically and moves reflectance towards the truth.
#include "pipeline/refine/refine.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/color.h"
#include "pipeline/core/error.h"
#include "pipeline/shading/shading_map.h"
#include "tools/eval/metrics.h"
#include "tools/shading/degraded_reflectance.h"
#include "tools/synth/synth.h"

namespace rig::refine {
namespace {

cv::Mat srgbFloat(const cv::Mat& linear) {
  cv::Mat out(linear.size(), CV_32FC3);
  for (int v = 0; v < linear.rows; ++v) {
    for (int u = 0; u < linear.cols; ++u) {
      for (int c = 0; c < 3; ++c) {
        out.at<cv::Vec3f>(v, u)[c] =
            linearToSrgb(std::clamp(linear.at<cv::Vec3f>(v, u)[c], 0.f, 1.f));
      }
    }
  }
  return out;
}

double smse(const cv::Mat& r, const cv::Mat& gt) {
  return eval::reflectanceSmse(srgbFloat(r), srgbFloat(gt), eval::Region::Full);
}

// Piecewise-constant reflectance (three painted rectangles) under smooth coloured shading.
struct Toy {
  cv::Mat reflectance, shading, image;
  Toy() {
    const int h = 64, w = 128;
    reflectance = cv::Mat(h, w, CV_32FC3, cv::Scalar(0.6, 0.5, 0.4));
    reflectance(cv::Rect(10, 10, 40, 30)).setTo(cv::Scalar(0.2, 0.3, 0.7));
    reflectance(cv::Rect(70, 20, 30, 40)).setTo(cv::Scalar(0.8, 0.8, 0.2));
    reflectance(cv::Rect(30, 45, 60, 12)).setTo(cv::Scalar(0.1, 0.1, 0.1));
    shading = cv::Mat(h, w, CV_32FC3);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const float t = 1.f + 0.5f * std::sin(u * 0.05f) * std::cos(v * 0.07f);
        shading.at<cv::Vec3f>(v, u) = cv::Vec3f(1.2f * t, 1.0f * t, 0.9f * t);
      }
    }
    image = reflectance.mul(shading);
  }
};

TEST(Refine, EnergyNeverIncreasesAndConverges) {
  const Toy toy;
  const cv::Mat r0 = shading::degradedReflectance(toy.reflectance, toy.shading, 3);
  cv::Mat s0;
  cv::GaussianBlur(toy.shading, s0, cv::Size(0, 0), 6.0);
  RefineOptions options;
  options.outerIterations = 8;
  const RefineResult result = refineIntrinsics(toy.image, r0, s0 * 0.7, options);
  ASSERT_EQ(result.energy.size(), 9u);
  for (size_t k = 1; k < result.energy.size(); ++k) {
    EXPECT_LE(result.energy[k], result.energy[k - 1]) << k;
  }
  // Converging: the last step gains under 2 % of what the first did.
  const double first = result.energy[0] - result.energy[1];
  const double last = result.energy[7] - result.energy[8];
  EXPECT_GT(first, 0.0);
  EXPECT_LT(last, 0.02 * first);
}

// The half-size start: still never increases the energy, and still recovers the reflectance.
TEST(Refine, HalfSizeStartDescendsAndRecovers) {
  const Toy toy;
  const cv::Mat r0 = shading::degradedReflectance(toy.reflectance, toy.shading, 5);
  RefineOptions options;
  options.coarseLevels = 2;
  options.outerIterations = 2;
  const RefineResult result = refineIntrinsics(toy.image, r0, toy.shading * 2.0, options);
  ASSERT_EQ(result.energy.size(), 3u);
  for (size_t k = 1; k < result.energy.size(); ++k) {
    EXPECT_LT(result.energy[k], result.energy[k - 1]) << k;
  }
  const double before = smse(r0, toy.reflectance);
  const double after = smse(result.reflectance, toy.reflectance);
  EXPECT_LT(after, 0.5 * before) << before << " -> " << after;
}

TEST(Refine, RecoversPiecewiseConstantReflectance) {
  const Toy toy;
  const cv::Mat r0 = shading::degradedReflectance(toy.reflectance, toy.shading, 5);
  const RefineResult result = refineIntrinsics(toy.image, r0, toy.shading * 2.0);
  const double before = smse(r0, toy.reflectance);
  const double after = smse(result.reflectance, toy.reflectance);
  EXPECT_LT(after, 0.5 * before) << before << " -> " << after;
  // Reflectance times shading still explains the image.
  const cv::Mat product = result.reflectance.mul(result.shading);
  EXPECT_LT(cv::norm(product, toy.image, cv::NORM_L1) / cv::norm(toy.image, cv::NORM_L1), 0.05);
}

TEST(Refine, LowersReflectanceErrorOnASynthRoom) {
  synth::SynthOptions options;
  options.seed = 4;
  options.height = 64;
  options.width = 128;
  options.supersample = 1;
  const synth::SynthResult room = synth::synthesize(options);
  const synth::EquirectLayers& top = room.top;
  const cv::Mat r0 = shading::degradedReflectance(top.reflectance, top.shading, 1);
  const cv::Mat s0 = shading::shadingMap(top.radiance, top.depth, top.normal);
  const RefineResult result = refineIntrinsics(top.radiance, r0, s0);
  const double before = smse(r0, top.reflectance);
  const double after = smse(result.reflectance, top.reflectance);
  EXPECT_LT(after, before) << before << " -> " << after;
  for (size_t k = 1; k < result.energy.size(); ++k) {
    EXPECT_LE(result.energy[k], result.energy[k - 1]);
  }
}

// Light that R.S has no place for (a mirror image of a window on a glossy floor: the image
// there 2.5x what reflectance times shading gives) turns into paint without unexplainedClip;
// with it those pixels leave the data term and keep the start's reflectance (here the truth).
TEST(Refine, UnexplainedLightLeavesTheDataTermWithTheClip) {
  const Toy toy;
  const cv::Rect reflection(40, 30, 50, 20);
  cv::Mat image = toy.image.clone();
  image(reflection) *= 2.5;
  const auto patchError = [&](const RefineOptions& options) {
    const RefineResult result = refineIntrinsics(image, toy.reflectance, toy.shading, options);
    for (size_t k = 1; k < result.energy.size(); ++k) {
      EXPECT_LE(result.energy[k], result.energy[k - 1]);
    }
    // Reflectance is only known up to the scale s: compare R / mean R outside the patch.
    cv::Mat outside(image.size(), CV_8U, cv::Scalar(255));
    outside(reflection).setTo(0);
    const double ratio =
        cv::mean(result.reflectance, outside)[1] / cv::mean(toy.reflectance, outside)[1];
    return cv::norm(result.reflectance(reflection) / ratio, toy.reflectance(reflection),
                    cv::NORM_L1) /
           reflection.area();
  };
  RefineOptions withClip;
  withClip.unexplainedClip = 1.5f;
  const double without = patchError(RefineOptions{});
  const double with = patchError(withClip);
  EXPECT_GT(without, 0.05) << "the reflection did not reach R: the test shows nothing";
  EXPECT_LT(with, 0.3 * without) << without << " -> " << with;
  // Only the patch left the data term (1000 of the 8192 pixels).
  EXPECT_EQ(refineIntrinsics(image, toy.reflectance, toy.shading).dataShare, 1.0);
  EXPECT_NEAR(refineIntrinsics(image, toy.reflectance, toy.shading, withClip).dataShare,
              1.0 - static_cast<double>(reflection.area()) / image.total(), 0.01);
  // The clip applies only where unexplainedWhere allows: outside the patch it changes nothing.
  RefineOptions elsewhere = withClip;
  elsewhere.unexplainedWhere = cv::Mat(image.size(), CV_8U, cv::Scalar(255));
  elsewhere.unexplainedWhere(reflection).setTo(0);
  EXPECT_EQ(refineIntrinsics(image, toy.reflectance, toy.shading, elsewhere).dataShare, 1.0);
  EXPECT_DOUBLE_EQ(patchError(elsewhere), without);
  RefineOptions wrongMask = withClip;
  wrongMask.unexplainedWhere = cv::Mat(8, 16, CV_8U, cv::Scalar(255));
  EXPECT_THROW(refineIntrinsics(image, toy.reflectance, toy.shading, wrongMask), Error);
}

TEST(Refine, SameResultForAnyThreadCount) {
  const Toy toy;
  const cv::Mat r0 = shading::degradedReflectance(toy.reflectance, toy.shading, 2);
  RefineOptions one;
  one.threads = 1;
  RefineOptions two;
  two.threads = 2;
  const RefineResult a = refineIntrinsics(toy.image, r0, toy.shading, one);
  const RefineResult b = refineIntrinsics(toy.image, r0, toy.shading, two);
  EXPECT_EQ(cv::norm(a.reflectance, b.reflectance, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.shading, b.shading, cv::NORM_INF), 0.0);
}

// An HDR image can hold +inf where every exposure clipped: that pixel is a light, left out of
// the data term, not a reason to refuse the whole image (0 x inf made the scale NaN).
TEST(Refine, AnInfinitePixelIsTreatedAsALight) {
  Toy toy;
  cv::Mat image = toy.image.clone();
  image.at<cv::Vec3f>(5, 5) = cv::Vec3f(std::numeric_limits<float>::infinity(), 1.f, 1.f);
  image.at<cv::Vec3f>(6, 6)[1] = std::numeric_limits<float>::quiet_NaN();
  const RefineResult result = refineIntrinsics(image, toy.reflectance, toy.shading);
  EXPECT_TRUE(cv::checkRange(result.reflectance));
  EXPECT_TRUE(std::isfinite(result.scale));
  EXPECT_LT(smse(result.reflectance, toy.reflectance), 1e-3);
}

TEST(Refine, BadInputThrows) {
  const Toy toy;
  EXPECT_THROW(refineIntrinsics(toy.image, toy.reflectance, cv::Mat(8, 16, CV_32FC3)), Error);
  EXPECT_THROW(refineIntrinsics(cv::Mat(64, 128, CV_32FC3, cv::Scalar::all(0)), toy.reflectance,
                                toy.shading),
               Error);
  EXPECT_THROW(
      refineIntrinsics(toy.image, toy.reflectance, cv::Mat(64, 128, CV_32FC3, cv::Scalar::all(0))),
      Error);
  RefineOptions bad;
  bad.pull = 0.f;
  EXPECT_THROW(refineIntrinsics(toy.image, toy.reflectance, toy.shading, bad), Error);
  RefineOptions clipBelowOne;
  clipBelowOne.unexplainedClip = 0.5f;
  EXPECT_THROW(refineIntrinsics(toy.image, toy.reflectance, toy.shading, clipBelowOne), Error);
}

}  // namespace
}  // namespace rig::refine
