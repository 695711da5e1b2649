// Sphere insertion: mirror reflection geometry, diffuse shading, occlusion, anti-aliasing.
#include "pipeline/insert/sphere_insert.h"

#include <cmath>

#include <gtest/gtest.h>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"
#include "pipeline/envlight/near_field_light.h"
#include "tests/envlight/scenes.h"

namespace rig::insert {
namespace {

TEST(SphereInsert, MirrorCentreReflectsTheViewRayBackTowardsTheCamera) {
  const double roomRadius = 3.0;
  const auto capture = test::sphereRoom(128, roomRadius);
  const Equirect grid = Equirect::of(capture.linear);
  const int u = 150, v = 70;  // any pixel: the sphere centre lies on its ray
  const Eigen::Vector3d axis = grid.direction(u, v);
  Sphere mirror;
  mirror.centre = axis * 1.2;
  mirror.radius = 0.3;
  mirror.illumination = envlight::NearFieldLight(capture.linear, capture.depth)
                            .illuminationMap(mirror.centre, cv::Size(512, 256));
  const cv::Mat out = insertSpheres(capture.linear, capture.depth, {mirror});
  // The ray through the centre hits the sphere head-on and comes straight back: it sees the
  // room wall behind the camera, at direction -axis, not the wall behind the sphere.
  const cv::Vec3f expected = test::directionColor(-axis);
  const cv::Vec3f got = out.at<cv::Vec3f>(v, u);
  EXPECT_LT(cv::norm(got - expected, cv::NORM_INF), 0.02)
      << "got " << got << " expected " << expected;
  EXPECT_GT(cv::norm(got - capture.linear.at<cv::Vec3f>(v, u), cv::NORM_INF), 0.3);
}

TEST(SphereInsert, DiffuseSphereUnderUniformLightIsItsAlbedo) {
  const auto capture = test::sphereRoom(64, 3.0);
  Sphere grey;
  grey.centre = {0.2, 0.1, 1.0};
  grey.radius = 0.2;
  grey.material = Material::Diffuse;
  grey.albedo = 0.8f;
  grey.illumination = cv::Mat(32, 64, CV_32FC3, cv::Scalar::all(1.0));
  const cv::Mat out = insertSpheres(capture.linear, capture.depth, {grey});
  const Eigen::Vector2d centre = Equirect::of(out).pixel(grey.centre);
  const cv::Vec3f got = out.at<cv::Vec3f>(static_cast<int>(std::lround(centre.y())),
                                          static_cast<int>(std::lround(centre.x())));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], 0.8, 0.01);
}

// Rendering a uniform white sphere over black: the anti-aliased coverage, weighted by texel solid
// angle, adds up to the sphere's solid angle seen from the camera.
TEST(SphereInsert, EdgesAreAntiAliasedAndCoverageMatchesSolidAngle) {
  const int h = 128;
  const cv::Mat black(h, 2 * h, CV_32FC3, cv::Scalar::all(0));
  const cv::Mat far(h, 2 * h, CV_32F, cv::Scalar(10));
  Sphere s;
  s.centre = {0.5, -0.3, 1.2};
  s.radius = 0.25;
  s.material = Material::Diffuse;
  s.albedo = 1.f;
  s.illumination = cv::Mat(16, 32, CV_32FC3, cv::Scalar::all(1.0));
  const cv::Mat out = insertSpheres(black, far, {s});
  const Equirect grid = Equirect::of(out);
  double covered = 0;
  int partial = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < 2 * h; ++u) {
      const float value = out.at<cv::Vec3f>(v, u)[0];
      covered += value * grid.texelSolidAngle(v);
      partial += value > 0.02f && value < 0.98f;
    }
  }
  const double alpha = std::asin(s.radius / s.centre.norm());
  EXPECT_NEAR(covered, 2 * M_PI * (1 - std::cos(alpha)), 0.015 * 2 * M_PI * (1 - std::cos(alpha)));
  EXPECT_GT(partial, 20);
}

TEST(SphereInsert, NearerSceneGeometryOccludesTheSphere) {
  const int h = 64;
  const Equirect grid(2 * h, h);
  auto capture = test::sphereRoom(h, 5.0);
  // A wall 1 m ahead covering +-30 deg around +z; the sphere sits 2 m ahead, behind it.
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < 2 * h; ++u) {
      if (grid.direction(u, v).z() > std::cos(30 * M_PI / 180)) capture.depth.at<float>(v, u) = 1.f;
    }
  }
  Sphere s;
  s.centre = {0.0, 0.0, 2.0};
  s.radius = 0.3;
  s.illumination = cv::Mat(16, 32, CV_32FC3, cv::Scalar(0, 5, 0));
  const cv::Mat hidden = insertSpheres(capture.linear, capture.depth, {s});
  EXPECT_EQ(cv::norm(hidden, capture.linear, cv::NORM_INF), 0.0);
  // Without the wall the same sphere shows.
  const cv::Mat open(h, 2 * h, CV_32F, cv::Scalar(5));
  const cv::Mat shown = insertSpheres(capture.linear, open, {s});
  EXPECT_GT(cv::norm(shown, capture.linear, cv::NORM_INF), 1.0);
}

TEST(SphereInsert, PartlyHiddenSphereShowsOnlyItsFreeSide) {
  const int h = 64;
  const Equirect grid(2 * h, h);
  auto capture = test::sphereRoom(h, 5.0);
  // A post 1 m away on the left (x < 0) half of the view ahead.
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < 2 * h; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      if (d.z() > 0.5 && d.x() < 0) capture.depth.at<float>(v, u) = 1.f;
    }
  }
  Sphere s;
  s.centre = grid.direction(h + 3, h / 2) * 2.0;  // just right of the post's edge
  s.radius = 0.4;
  s.illumination = cv::Mat(16, 32, CV_32FC3, cv::Scalar(0, 5, 0));
  const cv::Mat out = insertSpheres(capture.linear, capture.depth, {s});
  int changedBehindPost = 0, changedFree = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < 2 * h; ++u) {
      const bool changed = out.at<cv::Vec3f>(v, u) != capture.linear.at<cv::Vec3f>(v, u);
      (capture.depth.at<float>(v, u) < 2.f ? changedBehindPost : changedFree) += changed;
    }
  }
  EXPECT_EQ(changedBehindPost, 0);
  EXPECT_GT(changedFree, 20);
}

TEST(SphereInsert, RejectsBadInputs) {
  const auto capture = test::sphereRoom(16, 3.0);
  Sphere s;
  s.centre = {0, 0, 1};
  s.radius = 0.2;
  s.illumination = cv::Mat(16, 32, CV_32FC3, cv::Scalar::all(1));
  EXPECT_NO_THROW(insertSpheres(capture.linear, capture.depth, {s}));
  Sphere containsCamera = s;
  containsCamera.radius = 1.5;
  EXPECT_THROW(insertSpheres(capture.linear, capture.depth, {containsCamera}), Error);
  Sphere zeroRadius = s;
  zeroRadius.radius = 0;
  EXPECT_THROW(insertSpheres(capture.linear, capture.depth, {zeroRadius}), Error);
  Sphere noMap = s;
  noMap.illumination = cv::Mat();
  EXPECT_THROW(insertSpheres(capture.linear, capture.depth, {noMap}), Error);
  const cv::Mat smallDepth(8, 16, CV_32F, cv::Scalar(3));
  EXPECT_THROW(insertSpheres(capture.linear, smallDepth, {s}), Error);
  const cv::Mat square(16, 16, CV_32FC3, cv::Scalar::all(0));
  EXPECT_THROW(insertSpheres(square, capture.depth, {s}), Error);
}

}  // namespace
}  // namespace rig::insert
