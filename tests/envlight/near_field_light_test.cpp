// Illumination maps from the near-field light: identity at the camera, z-buffer, geometry.
#include "pipeline/envlight/near_field_light.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "tests/envlight/scenes.h"

namespace rig::envlight {
namespace {

using test::directionColor;
using test::sphereRoom;

bool allFinite(const cv::Mat& m) {
  return cv::checkRange(m, true, nullptr, -1e30, 1e30);
}

TEST(NearFieldLight, MapAtTheCameraCentreReproducesTheCapture) {
  const auto capture = sphereRoom(32, 3.0);
  // Distinct colours per pixel, so a one-texel shift would show.
  cv::randu(capture.linear, 0.f, 1.f);
  const NearFieldLight light(capture.linear, capture.depth);
  EXPECT_EQ(light.lightCount(), 32u * 64u);
  const cv::Mat map = light.illuminationMap(Eigen::Vector3d::Zero(), capture.linear.size());
  EXPECT_EQ(cv::norm(map, capture.linear, cv::NORM_INF), 0.0);
}

TEST(NearFieldLight, MapAtTheCameraCentreWithHolesFillsFromNeighbours) {
  auto capture = sphereRoom(32, 3.0);
  capture.depth.at<float>(10, 20) = 0.f;  // one pixel without depth
  const NearFieldLight light(capture.linear, capture.depth);
  const cv::Mat map = light.illuminationMap(Eigen::Vector3d::Zero(), capture.linear.size());
  const cv::Vec3f hole = map.at<cv::Vec3f>(10, 20);
  bool fromNeighbour = false;
  for (auto [dv, du] : {std::pair{0, 1}, {0, -1}, {1, 0}, {-1, 0}}) {
    fromNeighbour |= hole == capture.linear.at<cv::Vec3f>(10 + dv, 20 + du);
  }
  EXPECT_TRUE(fromNeighbour);
  cv::Mat rest = map.clone();
  rest.at<cv::Vec3f>(10, 20) = capture.linear.at<cv::Vec3f>(10, 20);
  EXPECT_EQ(cv::norm(rest, capture.linear, cv::NORM_INF), 0.0);
}

// Two lights on one line of sight from the map point: only the nearer may show, whatever their
// order in the capture. With only these two lights, it then fills the whole map.
void expectNearerLightWins(int nearPixelU, int farPixelU) {
  const Equirect grid(64, 32);
  cv::Mat linear(32, 64, CV_32FC3, cv::Scalar::all(0));
  cv::Mat depth(32, 64, CV_32F, cv::Scalar(0));
  const int v = 12;
  linear.at<cv::Vec3f>(v, nearPixelU) = cv::Vec3f(1, 0, 0);
  linear.at<cv::Vec3f>(v, farPixelU) = cv::Vec3f(0, 0, 1);
  depth.at<float>(v, nearPixelU) = 1.f;
  depth.at<float>(v, farPixelU) = 2.f;
  const Eigen::Vector3d nearPoint = grid.direction(nearPixelU, v) * 1.0;
  const Eigen::Vector3d farPoint = grid.direction(farPixelU, v) * 2.0;
  // Beyond the near light as seen from the far one: both lie straight ahead.
  const Eigen::Vector3d at = nearPoint + 0.5 * (nearPoint - farPoint);
  const NearFieldLight light(linear, depth);
  const cv::Mat map = light.illuminationMap(at, cv::Size(64, 32));
  cv::Mat red(32, 64, CV_32FC3, cv::Scalar(1, 0, 0));
  EXPECT_EQ(cv::norm(map, red, cv::NORM_INF), 0.0)
      << "near light at column " << nearPixelU << ", far at " << farPixelU;
}

TEST(NearFieldLight, ZBufferKeepsTheNearestOfTwoLightsOnOneTexel) {
  expectNearerLightWins(10, 30);  // near light first in capture order
  expectNearerLightWins(30, 10);  // near light last
}

// In a sphere room, the map at x' in direction w shows the wall where x' + t w leaves the
// sphere; its colour is known analytically.
TEST(NearFieldLight, SphereRoomMapMatchesTheAnalyticReprojection) {
  const double radius = 2.0;
  const auto capture = sphereRoom(128, radius);
  const NearFieldLight light(capture.linear, capture.depth);
  for (const Eigen::Vector3d& at :
       {Eigen::Vector3d(0.3, -0.2, 0.5), Eigen::Vector3d(-1.2, 0.4, 0.3)}) {
    const cv::Mat map = light.illuminationMap(at, cv::Size(128, 64));
    const Equirect grid(128, 64);
    double sumError = 0, worst = 0;
    for (int v = 0; v < 64; ++v) {
      for (int u = 0; u < 128; ++u) {
        const Eigen::Vector3d wall = test::exitPoint(at, grid.direction(u, v), radius);
        const cv::Vec3f expected = directionColor(wall.normalized());
        const double error = cv::norm(map.at<cv::Vec3f>(v, u) - expected, cv::NORM_INF);
        sumError += error;
        worst = std::max(worst, error);
      }
    }
    // The capture pixel nearest the wall point is at most ~half a capture pixel (0.012 rad)
    // plus the texel's half width seen from x' away; the colour slope is 0.4 per radian. The
    // fill may pick a neighbour one texel farther than the true nearest near the poles.
    EXPECT_LT(sumError / (128 * 64), 0.006) << at.transpose();
    EXPECT_LT(worst, 0.035) << at.transpose();
  }
}

// Walking up to a foreground object magnifies it: its samples spread apart and, without
// splats, the background behind it shows through the gaps.
TEST(NearFieldLight, SplatKeepsTheBackgroundFromShowingThroughAForeground) {
  const int h = 64;
  const Equirect grid(2 * h, h);
  cv::Mat linear(h, 2 * h, CV_32FC3, cv::Scalar(0, 1, 0));  // green background room, 4 m
  cv::Mat depth(h, 2 * h, CV_32F, cv::Scalar(4));
  const double capCos = std::cos(25 * M_PI / 180);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < 2 * h; ++u) {
      if (grid.direction(u, v).z() > capCos) {  // red cap 1 m ahead
        linear.at<cv::Vec3f>(v, u) = cv::Vec3f(1, 0, 0);
        depth.at<float>(v, u) = 1.f;
      }
    }
  }
  const NearFieldLight light(linear, depth);
  const Eigen::Vector3d at(0.05, 0.0, 0.6);
  const cv::Size size(512, 256);
  const Equirect mapGrid(size.width, size.height);
  MapOptions splat;
  splat.splat = true;
  const cv::Mat plain = light.illuminationMap(at, size);
  const cv::Mat splatted = light.illuminationMap(at, size, splat);
  int capTexels = 0, leaksPlain = 0, leaksSplat = 0;
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const Eigen::Vector3d onCap = test::exitPoint(at, mapGrid.direction(u, v), 1.0);
      // Well inside the cap as seen from `at`, away from its rim.
      if (onCap.normalized().z() < std::cos(20 * M_PI / 180)) continue;
      ++capTexels;
      leaksPlain += plain.at<cv::Vec3f>(v, u)[1] > 0.5f;
      leaksSplat += splatted.at<cv::Vec3f>(v, u)[1] > 0.5f;
    }
  }
  ASSERT_GT(capTexels, 1000);
  EXPECT_GT(leaksPlain, 0);  // the artefact exists...
  EXPECT_LT(leaksSplat, leaksPlain / 4 + 1) << leaksPlain << " leaks without splats";
}

TEST(NearFieldLight, SplatKeepsAnOpenRoomAboutAsAccurate) {
  const double radius = 2.0;
  const auto capture = sphereRoom(32, radius);
  const NearFieldLight light(capture.linear, capture.depth);
  const Eigen::Vector3d at(0.0, 0.0, 1.7);  // 0.3 m from the wall: it is magnified ~6x
  const cv::Size size(256, 128);
  MapOptions splat;
  splat.splat = true;
  const Equirect grid(size.width, size.height);
  double errorNearest = 0, errorSplat = 0;
  const cv::Mat nearest = light.illuminationMap(at, size);
  const cv::Mat splatted = light.illuminationMap(at, size, splat);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const cv::Vec3f expected =
          directionColor(test::exitPoint(at, grid.direction(u, v), radius).normalized());
      errorNearest += cv::norm(nearest.at<cv::Vec3f>(v, u) - expected, cv::NORM_L1);
      errorSplat += cv::norm(splatted.at<cv::Vec3f>(v, u) - expected, cv::NORM_L1);
    }
  }
  EXPECT_LE(errorSplat, errorNearest * 1.1);
  EXPECT_TRUE(allFinite(splatted));
}

TEST(NearFieldLight, MapsAreFiniteAndFullAtManyPoints) {
  auto capture = sphereRoom(32, 2.5);
  // Ragged holes, NaN and inf depth, NaN colours: none may leak into a map.
  for (int v = 0; v < 32; v += 3) capture.depth.at<float>(v, (7 * v) % 64) = 0.f;
  capture.depth.at<float>(5, 5) = std::numeric_limits<float>::quiet_NaN();
  capture.depth.at<float>(6, 6) = std::numeric_limits<float>::infinity();
  capture.linear.at<cv::Vec3f>(7, 7) = cv::Vec3f(std::nanf(""), 1, 1);
  const NearFieldLight light(capture.linear, capture.depth);
  for (const Eigen::Vector3d& at :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, -2.3, 0), Eigen::Vector3d(1.5, 1.5, 0.5),
        Eigen::Vector3d(0, 0.2, -2.4)}) {
    for (const cv::Size& size : {cv::Size(64, 32), cv::Size(8, 4), cv::Size(512, 256)}) {
      const cv::Mat map = light.illuminationMap(at, size);
      EXPECT_TRUE(allFinite(map)) << at.transpose();
      const cv::Mat index = light.nearestLightIndex(at, size);
      double lowest = 0;
      cv::minMaxLoc(index, &lowest);
      EXPECT_GE(lowest, 0.0) << "a texel was left empty at " << at.transpose();
    }
  }
}

TEST(NearFieldLight, RejectsBadInputs) {
  const auto good = sphereRoom(16, 2.0);
  cv::Mat notEquirect(16, 16, CV_32FC3, cv::Scalar::all(0.5));
  cv::Mat otherSize(8, 16, CV_32F, cv::Scalar(2));
  cv::Mat empty(16, 32, CV_32F, cv::Scalar(0));
  cv::Mat allNan(16, 32, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_THROW(NearFieldLight(notEquirect, good.depth), Error);
  EXPECT_THROW(NearFieldLight(good.linear, otherSize), Error);
  EXPECT_THROW(NearFieldLight(good.linear, empty), Error);
  EXPECT_THROW(NearFieldLight(good.linear, allNan), Error);
  EXPECT_THROW(NearFieldLight(good.linear, cv::Mat()), Error);

  const NearFieldLight light(good.linear, good.depth);
  // Behind the wall (the room has radius 2), on it, not finite, a bad map size.
  EXPECT_THROW(light.illuminationMap({0, 0, 2.5}, cv::Size(32, 16)), Error);
  EXPECT_THROW(light.illuminationMap({2.0, 0, 0}, cv::Size(32, 16)), Error);
  EXPECT_THROW(light.illuminationMap({std::nan(""), 0, 0}, cv::Size(32, 16)), Error);
  EXPECT_THROW(light.illuminationMap({0, 0, 1}, cv::Size(30, 16)), Error);
  EXPECT_THROW(light.illuminationMap({0, 0, 1}, cv::Size(0, 0)), Error);
  // The camera centre is refused when a minimum distance is asked for (the commands do).
  EXPECT_THROW(light.requireProbePoint({0, 0, 1e-4}, 1e-3), Error);
  EXPECT_NO_THROW(light.requireProbePoint({0, 0, 1.0}, 1e-3));
  try {
    light.requireProbePoint({0, 0, 2.5}, 1e-3);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("inside the scene geometry"), std::string::npos);
  }
}

// A bright lamp (a square 1.2 m ahead) in front of a dim room (a sphere of 4 m).
constexpr float kLampZ = 1.2f, kLampHalf = 0.25f, kLampRadiance = 10.f, kRoomRadiance = 0.2f;
struct LampScene {
  cv::Mat linear, depth;
};
LampScene lampScene(int height) {
  const Equirect grid(2 * height, height);
  LampScene scene{cv::Mat(height, 2 * height, CV_32FC3), cv::Mat(height, 2 * height, CV_32F)};
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < 2 * height; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      const double t = d.z() > 1e-9 ? kLampZ / d.z() : 0.0;
      const bool lamp =
          t > 0 && std::abs(t * d.x()) <= kLampHalf && std::abs(t * d.y()) <= kLampHalf;
      scene.depth.at<float>(v, u) = lamp ? static_cast<float>(t) : 4.f;
      scene.linear.at<cv::Vec3f>(v, u) = cv::Vec3f::all(lamp ? kLampRadiance : kRoomRadiance);
    }
  }
  return scene;
}

// The sheet spans exactly the occlusion edges: per pair of neighbours (row, column, both
// diagonals; columns wrap) whose depths differ by more than the ratio, `perEdge` lights on the
// segment between their points, in the darker colour. A map point beside the lamp, which sees
// behind its edge, shows some of them.
TEST(NearFieldLight, OcclusionSheetSpansTheEdgesInTheDarkerColour) {
  const LampScene scene = lampScene(32);
  const int h = scene.depth.rows, w = scene.depth.cols;
  CloudOptions sheet;
  sheet.sheetLightsPerEdge = 3;
  int edges = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float d = scene.depth.at<float>(v, u);
      const auto edge = [&](int vv, int uu) {
        if (vv >= h) return 0;
        const float e = scene.depth.at<float>(vv, (uu + w) % w);
        return (std::max(d, e) > sheet.sheetDepthRatio * std::min(d, e)) ? 1 : 0;
      };
      edges += edge(v, u + 1) + edge(v + 1, u) + edge(v + 1, u + 1) + edge(v + 1, u - 1);
    }
  }
  ASSERT_GT(edges, 8);
  const NearFieldLight plain(scene.linear, scene.depth);
  const NearFieldLight sheeted(scene.linear, scene.depth, sheet);
  EXPECT_EQ(plain.sheetLightCount(), 0u);
  EXPECT_EQ(sheeted.sheetLightCount(), static_cast<size_t>(3 * edges));
  EXPECT_EQ(sheeted.lightCount(), plain.lightCount() + sheeted.sheetLightCount());
  for (size_t i = plain.lightCount(); i < sheeted.lightCount(); ++i) {
    EXPECT_EQ(sheeted.lightColor(i), Eigen::Vector3f::Constant(kRoomRadiance));
    const float r = sheeted.lightPosition(i).norm();
    EXPECT_GT(r, kLampZ);
    EXPECT_LT(r, 4.f);
  }
  const cv::Mat shown =
      sheeted.nearestLightIndex(Eigen::Vector3d(0.9, 0.0, 0.2), cv::Size(128, 64));
  int sheetTexels = 0;
  for (int t = 0; t < shown.rows * shown.cols; ++t) {
    sheetTexels += shown.ptr<int32_t>()[t] >= static_cast<int32_t>(plain.lightCount());
  }
  EXPECT_GT(sheetTexels, 10) << "the sheet does not close the gap behind the lamp's edge";
}

TEST(NearFieldLight, OcclusionSheetNeedsAnEdgeAndSaneOptions) {
  const auto capture = sphereRoom(32, 3.0);
  CloudOptions sheet;
  sheet.sheetLightsPerEdge = 4;
  EXPECT_EQ(NearFieldLight(capture.linear, capture.depth, sheet).sheetLightCount(), 0u)
      << "a room of one depth has no occlusion edge";
  CloudOptions bad = sheet;
  bad.sheetLightsPerEdge = -1;
  EXPECT_THROW(NearFieldLight(capture.linear, capture.depth, bad), Error);
  bad = sheet;
  bad.sheetDepthRatio = 1.f;
  EXPECT_THROW(NearFieldLight(capture.linear, capture.depth, bad), Error);
}

}  // namespace
}  // namespace rig::envlight
