// The fast shading map against closed forms, brute force and rig synth's ground truth.
#include "pipeline/shading/shading_map.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/point_cloud.h"
#include "pipeline/shading/exact_shading.h"
#include "tools/synth/synth.h"

namespace rig::shading {
namespace {

// A closed sphere of radius 3 around the camera with uniform radiance L: every inward-facing
// point receives E = pi L, so the shading is L everywhere.
struct UniformSphere {
  cv::Mat rgb, depth, normals;
  explicit UniformSphere(const cv::Vec3f& radiance, int h = 32) {
    const Equirect grid(2 * h, h);
    rgb = cv::Mat(h, 2 * h, CV_32FC3, cv::Scalar(radiance[0], radiance[1], radiance[2]));
    depth = cv::Mat(h, 2 * h, CV_32F, cv::Scalar(3.f));
    normals = cv::Mat(h, 2 * h, CV_32FC3);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < 2 * h; ++u) {
        const Eigen::Vector3d d = -grid.direction(u, v);
        normals.at<cv::Vec3f>(v, u) = cv::Vec3f(d.x(), d.y(), d.z());
      }
    }
  }
};

TEST(ShadingMap, UniformEnclosureShadesToItsRadiance) {
  const cv::Vec3f radiance(0.2f, 0.4f, 0.8f);
  const UniformSphere scene(radiance);
  ShadingOptions options;
  options.probeSpacing = 4;
  const cv::Mat shading = shadingMap(scene.rgb, scene.depth, scene.normals, options);
  for (int v = 0; v < shading.rows; ++v) {
    for (int u = 0; u < shading.cols; ++u) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(shading.at<cv::Vec3f>(v, u)[c], radiance[c], 0.03 * radiance[c])
            << u << "," << v;
      }
    }
  }
  // The brute force agrees too.
  const envlight::NearFieldLight light(scene.rgb, scene.depth);
  const Eigen::Vector3f exact =
      exactShading(light, Eigen::Vector3f(0, 0, 3), Eigen::Vector3f(0, 0, -1), cv::Size(128, 64));
  EXPECT_NEAR(exact[2], radiance[2], 0.02 * radiance[2]);
}

TEST(ShadingMap, NearFieldGeometryMatchesTheClosedForm) {
  // The sphere's upper half (y < 0) glows with radiance 1, its lower half is dark. From a point
  // at height y facing up, the glowing part is the cone inside the equator circle, half-angle
  // a = atan(3 / y), whose cosine-weighted share is sin^2 a = 9 / (9 + y^2); facing down, a point
  // below the equator sees only the dark half.
  const int h = 32;
  UniformSphere scene(cv::Vec3f(0, 0, 0), h);
  scene.rgb.rowRange(0, h / 2).setTo(cv::Scalar(1, 1, 1));
  const envlight::NearFieldLight light(scene.rgb, scene.depth);
  const cv::Size mapSize(128, 64);
  const Eigen::Vector3f up =
      exactShading(light, Eigen::Vector3f(0, 2.f, 0), Eigen::Vector3f(0, -1, 0), mapSize);
  const Eigen::Vector3f down =
      exactShading(light, Eigen::Vector3f(0, 2.f, 0), Eigen::Vector3f(0, 1, 0), mapSize);
  EXPECT_NEAR(up[0], 9.0 / 13.0, 0.04);
  EXPECT_NEAR(down[0], 0.0, 0.01);
  // The fast map at the floor and ceiling poles (y = +-3, share 1/2 both ways).
  const cv::Mat fast = shadingMap(scene.rgb, scene.depth, scene.normals);
  EXPECT_NEAR(fast.at<cv::Vec3f>(h - 1, 0)[0], 0.5, 0.06);
  EXPECT_NEAR(fast.at<cv::Vec3f>(0, 0)[0], 0.5, 0.06);
  // Half-way up the wall (just below the equator, facing inwards) it sees both halves equally.
  EXPECT_NEAR(fast.at<cv::Vec3f>(h / 2 + 1, 0)[0], 0.5, 0.1);
}

const synth::SynthResult& room() {
  static const synth::SynthResult result = [] {
    synth::SynthOptions options;
    options.seed = 3;
    options.height = 64;
    options.width = 128;
    options.supersample = 1;
    return synth::synthesize(options);
  }();
  return result;
}

bool emitter(const cv::Vec3f& reflectance) {
  return reflectance[0] > 0.999f && reflectance[1] > 0.999f && reflectance[2] > 0.999f;
}

TEST(ShadingMap, CloseToBruteForceAndToGroundTruthOnASynthRoom) {
  const synth::EquirectLayers& top = room().top;
  ShadingStats stats;
  ShadingOptions options;
  options.probeSpacing = 4;
  const cv::Mat fast = shadingMap(top.radiance, top.depth, top.normal, options, &stats);
  EXPECT_GT(stats.probes, 0);
  const envlight::NearFieldLight light(top.radiance, top.depth);
  const cv::Mat points = pointMapFromDepth(top.depth);
  std::mt19937 random(7);
  double error = 0, total = 0;
  for (int taken = 0; taken < 40;) {
    const int u = static_cast<int>(random() % 128), v = static_cast<int>(random() % 64);
    if (top.depth.at<float>(v, u) <= 0.f || emitter(top.reflectance.at<cv::Vec3f>(v, u))) continue;
    const cv::Vec3f p = points.at<cv::Vec3f>(v, u);
    const cv::Vec3f n = top.normal.at<cv::Vec3f>(v, u);
    const Eigen::Vector3f exact =
        exactShading(light, Eigen::Vector3f(p[0], p[1], p[2]), Eigen::Vector3f(n[0], n[1], n[2]),
                     cv::Size(128, 64));
    for (int c = 0; c < 3; ++c) {
      error += std::fabs(fast.at<cv::Vec3f>(v, u)[c] - exact[c]);
      total += exact[c];
    }
    ++taken;
  }
  EXPECT_LT(error / total, 0.12);
  // Against the renderer's shading, after one least-squares scale (the near-field light misses
  // what the camera does not see, and light bounced more than once).
  double fg = 0, ff = 0;
  for (int v = 0; v < 64; ++v) {
    for (int u = 0; u < 128; ++u) {
      if (emitter(top.reflectance.at<cv::Vec3f>(v, u))) continue;
      const cv::Vec3f f = fast.at<cv::Vec3f>(v, u), g = top.shading.at<cv::Vec3f>(v, u);
      fg += f.dot(g);
      ff += f.dot(f);
    }
  }
  const double s = fg / ff;
  double scaledError = 0, gtTotal = 0;
  for (int v = 0; v < 64; ++v) {
    for (int u = 0; u < 128; ++u) {
      if (emitter(top.reflectance.at<cv::Vec3f>(v, u))) continue;
      const cv::Vec3f f = fast.at<cv::Vec3f>(v, u), g = top.shading.at<cv::Vec3f>(v, u);
      for (int c = 0; c < 3; ++c) {
        scaledError += std::fabs(s * f[c] - g[c]);
        gtTotal += g[c];
      }
    }
  }
  EXPECT_LT(scaledError / gtTotal, 0.3);
  EXPECT_GT(s, 0.5);
  EXPECT_LT(s, 2.0);
}

TEST(ShadingMap, ProbePointsAreAlwaysAccepted) {
  const synth::EquirectLayers& top = room().top;
  const envlight::NearFieldLight light = blockAveragedLight(top.radiance, top.depth, 32);
  const cv::Mat points = pointMapFromDepth(top.depth);
  for (int v = 0; v < 64; ++v) {
    for (int u = 0; u < 128; ++u) {
      const cv::Vec3f p = points.at<cv::Vec3f>(v, u);
      const cv::Vec3f n = top.normal.at<cv::Vec3f>(v, u);
      ASSERT_NO_THROW(light.requireProbePoint(
          probePoint(light, Eigen::Vector3f(p[0], p[1], p[2]), Eigen::Vector3f(n[0], n[1], n[2])),
          0.0));
    }
  }
}

TEST(ShadingMap, ResultDoesNotDependOnThreads) {
  const synth::EquirectLayers& top = room().top;
  ShadingOptions one;
  one.threads = 1;
  ShadingOptions two;
  two.threads = 2;
  const cv::Mat a = shadingMap(top.radiance, top.depth, top.normal, one);
  const cv::Mat b = shadingMap(top.radiance, top.depth, top.normal, two);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(ShadingMap, BadInputThrows) {
  const UniformSphere scene(cv::Vec3f(1, 1, 1));
  EXPECT_THROW(shadingMap(scene.rgb, scene.depth, cv::Mat(16, 32, CV_32FC3)), Error);
  EXPECT_THROW(shadingMap(scene.rgb, cv::Mat(16, 32, CV_32F, cv::Scalar(1)), scene.normals), Error);
  ShadingOptions bad;
  bad.probeSpacing = -1;
  EXPECT_THROW(shadingMap(scene.rgb, scene.depth, scene.normals, bad), Error);
}

}  // namespace
}  // namespace rig::shading
