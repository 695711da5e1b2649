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

// Two panels in front of a room (a sphere of 4 m): a bright lamp 1.2 m ahead and a dark
// wardrobe 1.5 m behind, across the seam. Their colours and the room's differ per channel, so
// "the darker of the two, per channel" is neither side's colour.
constexpr float kPanelHalf = 0.25f, kRoomRadius = 4.f;
const cv::Vec3f kLampColour(0.1f, 5.f, 0.3f), kWardrobeColour(0.05f, 0.02f, 3.f),
    kRoomColour(2.f, 0.2f, 1.f);
struct PanelScene {
  cv::Mat linear, depth;
};
// Depth along direction d to a square panel at z = planeZ (0 when missed).
double panelHit(const Eigen::Vector3d& d, double planeZ) {
  const double t = d.z() * planeZ > 1e-9 ? planeZ / d.z() : 0.0;
  return t > 0 && std::abs(t * d.x()) <= kPanelHalf && std::abs(t * d.y()) <= kPanelHalf ? t : 0.0;
}
PanelScene panelScene(int height) {
  const Equirect grid(2 * height, height);
  PanelScene scene{cv::Mat(height, 2 * height, CV_32FC3), cv::Mat(height, 2 * height, CV_32F)};
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < 2 * height; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      const double lamp = panelHit(d, 1.2), wardrobe = panelHit(d, -1.5);
      const double depth = lamp > 0 ? lamp : (wardrobe > 0 ? wardrobe : kRoomRadius);
      scene.depth.at<float>(v, u) = static_cast<float>(depth);
      scene.linear.at<cv::Vec3f>(v, u) =
          lamp > 0 ? kLampColour : (wardrobe > 0 ? kWardrobeColour : kRoomColour);
    }
  }
  return scene;
}
// Neighbour pairs (row, column, both diagonals; columns wrap) whose depths differ by more than
// `ratio`.
int depthSteps(const cv::Mat& depth, float ratio) {
  const int h = depth.rows, w = depth.cols;
  int steps = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float d = depth.at<float>(v, u);
      for (auto [dv, du] : {std::pair{0, 1}, {1, 0}, {1, 1}, {1, -1}}) {
        if (v + dv >= h) continue;
        const float e = depth.at<float>(v + dv, (u + du + w) % w);
        steps += std::max(d, e) > ratio * std::min(d, e);
      }
    }
  }
  return steps;
}

// The sheet spans exactly the depth steps: per step `perEdge` lights on the segment between the
// two points, each channel the darker of the two. A map point beside the lamp, which sees
// behind its edge, shows some of them.
TEST(NearFieldLight, OcclusionSheetSpansTheStepsInTheDarkerColour) {
  const PanelScene scene = panelScene(32);
  CloudOptions sheet;
  sheet.sheetLightsPerEdge = 3;
  const int steps = depthSteps(scene.depth, sheet.sheetDepthRatio);
  ASSERT_GT(steps, 16);
  const NearFieldLight plain(scene.linear, scene.depth);
  const NearFieldLight sheeted(scene.linear, scene.depth, sheet);
  EXPECT_EQ(plain.sheetLightCount(), 0u);
  EXPECT_EQ(plain.lightCount(), static_cast<size_t>(scene.depth.total()));
  EXPECT_EQ(sheeted.lightCount(), scene.depth.total() + 3u * steps);
  int lampSide = 0, wardrobeSide = 0;
  for (size_t i = plain.lightCount(); i < sheeted.lightCount(); ++i) {
    const Eigen::Vector3f colour = sheeted.lightColor(i);
    const Eigen::Vector3f position = sheeted.lightPosition(i);
    if (position.z() > 0) {
      ++lampSide;
      EXPECT_EQ(colour, Eigen::Vector3f(0.1f, 0.2f, 0.3f));
      EXPECT_GT(position.norm(), 1.2f);
    } else {
      ++wardrobeSide;
      EXPECT_EQ(colour, Eigen::Vector3f(0.05f, 0.02f, 1.f));
      EXPECT_GT(position.norm(), 1.5f);
    }
    EXPECT_LT(position.norm(), kRoomRadius);
  }
  EXPECT_GT(lampSide, 0);
  EXPECT_GT(wardrobeSide, 0) << "the wardrobe across the seam has no sheet";
  const cv::Mat shown =
      sheeted.nearestLightIndex(Eigen::Vector3d(0.9, 0.0, 0.2), cv::Size(128, 64));
  int sheetTexels = 0;
  for (int t = 0; t < shown.rows * shown.cols; ++t) {
    sheetTexels += shown.ptr<int32_t>()[t] >= static_cast<int32_t>(plain.lightCount());
  }
  EXPECT_GT(sheetTexels, 10) << "the sheet does not close the gap behind the lamp's edge";
}

// A floor seen at a grazing angle steps in depth by more than the ratio from row to row; the
// angle limit keeps only steps along the camera ray, which a room without occluders lacks.
TEST(NearFieldLight, OcclusionSheetAngleLimitSkipsSlantedSurfaces) {
  const int h = 32, w = 64;
  const Equirect grid(w, h);
  cv::Mat linear(h, w, CV_32FC3, cv::Scalar::all(0.5)), depth(h, w, CV_32F);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      // A flat floor 1.5 m below and a flat ceiling 1.2 m above, met by a round wall 5 m away:
      // seen from the camera they are at least 14 degrees off its rays.
      double t = 5.0;
      if (d.y() > 1e-6) t = std::min(t, 1.5 / d.y());
      if (d.y() < -1e-6) t = std::min(t, 1.2 / -d.y());
      depth.at<float>(v, u) = static_cast<float>(t);
    }
  }
  CloudOptions any;
  any.sheetLightsPerEdge = 2;
  CloudOptions alongTheRay = any;
  alongTheRay.sheetMaxRayAngleDegrees = 10.f;
  EXPECT_GT(NearFieldLight(linear, depth, any).sheetLightCount(), 100u);
  EXPECT_EQ(NearFieldLight(linear, depth, alongTheRay).sheetLightCount(), 0u);
}

TEST(NearFieldLight, OcclusionSheetNeedsAnEdgeAndSaneOptions) {
  const auto capture = sphereRoom(32, 3.0);
  CloudOptions sheet;
  sheet.sheetLightsPerEdge = 4;
  EXPECT_EQ(NearFieldLight(capture.linear, capture.depth, sheet).sheetLightCount(), 0u)
      << "a room of one depth has no occlusion edge";
  for (const int lights : {-1, 17}) {
    CloudOptions bad = sheet;
    bad.sheetLightsPerEdge = lights;
    EXPECT_THROW(NearFieldLight(capture.linear, capture.depth, bad), Error) << lights;
  }
  for (const float ratio : {1.f, std::numeric_limits<float>::quiet_NaN()}) {
    CloudOptions bad = sheet;
    bad.sheetDepthRatio = ratio;
    EXPECT_THROW(NearFieldLight(capture.linear, capture.depth, bad), Error) << ratio;
  }
  CloudOptions bad = sheet;
  bad.sheetMaxRayAngleDegrees = 0.f;
  EXPECT_THROW(NearFieldLight(capture.linear, capture.depth, bad), Error);
}

}  // namespace
}  // namespace rig::envlight
