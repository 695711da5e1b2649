// Tests of the plane flattening on an analytic box room (tools/synth/box_room.h): slow variation
// on a plane goes, materials, texture and non-planar pixels stay, the seam is one plane, the
// product with the shading is kept, bad input.
#include "pipeline/refine/plane_flattening.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/error.h"
#include "tools/synth/box_room.h"

namespace rig::refine {
namespace {

using synth::BoxRoom;
using synth::boxRoom;
constexpr int kWallPosZ = synth::kWallPosZ, kWallNegZ = synth::kWallNegZ;
constexpr int kCeiling = synth::kBoxCeiling;

// Smooth bump of height `gain` (log) around a point of the room, sigma in metres.
double bump(const cv::Vec3f& x, const cv::Vec3f& centre, double sigma, double gain) {
  const cv::Vec3f d = x - centre;
  return gain * std::exp(-d.dot(d) / (2 * sigma * sigma));
}

// Fine texture: +-2 % per pixel, a log step of at most ~0.04, under the edge threshold.
double texture(int u, int v) {
  return 0.02 * std::sin(1.7 * u + 2.3 * v) * std::cos(0.9 * u);
}

struct Stats {
  double mean = 0, spread = 0;
  int count = 0;
};

template <typename Select>
Stats logStats(const cv::Mat& reflectance, Select select) {
  std::vector<double> values;
  for (int v = 0; v < reflectance.rows; ++v) {
    for (int u = 0; u < reflectance.cols; ++u) {
      if (!select(u, v)) continue;
      const cv::Vec3f r = reflectance.at<cv::Vec3f>(v, u);
      values.push_back(std::log((r[0] + r[1] + r[2]) / 3.0));
    }
  }
  Stats s;
  s.count = static_cast<int>(values.size());
  for (double x : values) s.mean += x / s.count;
  for (double x : values) s.spread += (x - s.mean) * (x - s.mean) / s.count;
  s.spread = std::sqrt(s.spread);
  return s;
}

constexpr int kRows = 128;

TEST(PlaneFlattening, TakesASlowPatchOffTheCeilingAndKeepsItsTexture) {
  const BoxRoom room = boxRoom(kRows);
  cv::Mat reflectance(room.depth.size(), CV_32FC3);
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      const cv::Vec3f x = room.points.at<cv::Vec3f>(v, u);
      // A lamp's glow left on the ceiling: +50 % around a point, a metre wide.
      const double glow = room.surface.at<uchar>(v, u) == kCeiling
                              ? bump(x, cv::Vec3f(0.8f, -1.2f, 1.0f), 0.6, std::log(1.5))
                              : 0.0;
      reflectance.at<cv::Vec3f>(v, u) =
          cv::Vec3f::all(static_cast<float>(0.5 * std::exp(glow + texture(u, v))));
    }
  }
  const PlaneFlattening flat = planeFlattening(reflectance, room.normal, room.depth);
  const cv::Mat out = flattenReflectance(reflectance, flat.logField);
  auto onCeiling = [&](int u, int v) { return room.surface.at<uchar>(v, u) == kCeiling; };
  const Stats before = logStats(reflectance, onCeiling);
  const Stats after = logStats(out, onCeiling);
  ASSERT_GT(before.count, 1000);
  EXPECT_GT(before.spread, 0.06);
  // What is left is about the texture's own spread (0.01-0.02) and the field's edges.
  EXPECT_LT(after.spread, 0.35 * before.spread) << before.spread << " -> " << after.spread;
  // Six planes (the box's four walls, floor, ceiling), most of the image on them.
  EXPECT_EQ(flat.planes, 6);
  EXPECT_GT(flat.planeShare, 0.95);
  // Fine texture stays: the pixel-to-pixel differences on the walls (no glow) are unchanged.
  double changed = 0, total = 0;
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u + 1 < 2 * kRows; ++u) {
      if (room.surface.at<uchar>(v, u) != kWallPosZ ||
          room.surface.at<uchar>(v, u + 1) != kWallPosZ)
        continue;
      const double a =
          std::log(reflectance.at<cv::Vec3f>(v, u + 1)[0] / reflectance.at<cv::Vec3f>(v, u)[0]);
      const double b = std::log(out.at<cv::Vec3f>(v, u + 1)[0] / out.at<cv::Vec3f>(v, u)[0]);
      changed += std::abs(a - b);
      total += std::abs(a);
    }
  }
  EXPECT_LT(changed, 0.1 * total);
}

TEST(PlaneFlattening, KeepsAPaintedPanelItsOwnLevel) {
  const BoxRoom room = boxRoom(kRows);
  cv::Mat reflectance(room.depth.size(), CV_32FC3);
  auto inPanel = [&](int u, int v) {
    const cv::Vec3f x = room.points.at<cv::Vec3f>(v, u);
    return room.surface.at<uchar>(v, u) == kWallPosZ && std::abs(x[0]) < 0.7f && x[1] > -0.5f &&
           x[1] < 0.8f;
  };
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      const double paint = inPanel(u, v) ? 0.04 : 0.5;
      reflectance.at<cv::Vec3f>(v, u) =
          cv::Vec3f::all(static_cast<float>(paint * std::exp(texture(u, v))));
    }
  }
  const PlaneFlattening flat = planeFlattening(reflectance, room.normal, room.depth);
  const cv::Mat out = flattenReflectance(reflectance, flat.logField);
  auto onWallOutside = [&](int u, int v) {
    return room.surface.at<uchar>(v, u) == kWallPosZ && !inPanel(u, v);
  };
  const Stats panelBefore = logStats(reflectance, inPanel);
  const Stats panelAfter = logStats(out, inPanel);
  const Stats wallBefore = logStats(reflectance, onWallOutside);
  const Stats wallAfter = logStats(out, onWallOutside);
  ASSERT_GT(panelBefore.count, 200);
  // Nothing to flatten: the panel and the wall around it keep their levels within 3 %.
  EXPECT_NEAR(panelAfter.mean, panelBefore.mean, 0.03);
  EXPECT_NEAR(wallAfter.mean, wallBefore.mean, 0.03);
  double worst = 0;
  cv::minMaxLoc(cv::abs(flat.logField), nullptr, &worst);
  EXPECT_LT(worst, 0.05);
}

TEST(PlaneFlattening, JoinsAPatchAcrossTheSeam) {
  const BoxRoom room = boxRoom(kRows);
  cv::Mat reflectance(room.depth.size(), CV_32FC3);
  // A sun patch on the wall behind the camera (z = -2.5), which the seam (x = 0) cuts in two
  // unequal parts: apart, each would be flattened towards its own median.
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      const cv::Vec3f x = room.points.at<cv::Vec3f>(v, u);
      const double sun = room.surface.at<uchar>(v, u) == kWallNegZ
                             ? bump(x, cv::Vec3f(0.6f, 0.2f, -2.5f), 0.5, std::log(2.0))
                             : 0.0;
      reflectance.at<cv::Vec3f>(v, u) = cv::Vec3f::all(static_cast<float>(0.4 * std::exp(sun)));
    }
  }
  const PlaneFlattening flat = planeFlattening(reflectance, room.normal, room.depth);
  const cv::Mat out = flattenReflectance(reflectance, flat.logField);
  auto onBackWall = [&](int u, int v) { return room.surface.at<uchar>(v, u) == kWallNegZ; };
  const Stats before = logStats(reflectance, onBackWall);
  const Stats after = logStats(out, onBackWall);
  EXPECT_LT(after.spread, 0.35 * before.spread) << before.spread << " -> " << after.spread;
  // The field is as smooth across the seam as between any other two columns of that wall.
  double atSeam = 0, elsewhere = 0;
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      const int next = (u + 1) % (2 * kRows);
      if (!onBackWall(u, v) || !onBackWall(next, v)) continue;
      const double step =
          std::abs(flat.logField.at<float>(v, next) - flat.logField.at<float>(v, u));
      (next == 0 ? atSeam : elsewhere) = std::max(next == 0 ? atSeam : elsewhere, step);
    }
  }
  EXPECT_GT(elsewhere, 0.0);
  EXPECT_LE(atSeam, 1.5 * elsewhere) << atSeam << " at the seam, " << elsewhere << " elsewhere";
}

TEST(PlaneFlattening, LeavesPixelsOffThePlanesAlone) {
  const BoxRoom room = boxRoom(kRows);
  cv::Mat normal = room.normal.clone();
  cv::Mat reflectance(room.depth.size(), CV_32FC3);
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      const cv::Vec3f x = room.points.at<cv::Vec3f>(v, u);
      const double glow = bump(x, cv::Vec3f(0.8f, -1.2f, 1.0f), 0.6, std::log(1.5));
      reflectance.at<cv::Vec3f>(v, u) = cv::Vec3f::all(static_cast<float>(0.5 * std::exp(glow)));
      // The ceiling's normals tilted 30 degrees (a sloped or curved surface, or unknown):
      // no axis holds them.
      if (room.surface.at<uchar>(v, u) == kCeiling) normal.at<cv::Vec3f>(v, u) = {0.5f, 0.866f, 0};
    }
  }
  // Without feathering the ceiling keeps its values exactly.
  PlaneFlatteningOptions sharp;
  sharp.feather = false;
  const PlaneFlattening hard = planeFlattening(reflectance, normal, room.depth, sharp);
  EXPECT_EQ(hard.planes, 5);
  // Feathered, the walls' fields fade into it within the blur's reach (4 sigma) and no further.
  const PlaneFlattening flat = planeFlattening(reflectance, normal, room.depth);
  EXPECT_EQ(flat.planes, 5);
  cv::Mat offPlanes(room.depth.size(), CV_8U);
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      offPlanes.at<uchar>(v, u) = room.surface.at<uchar>(v, u) == kCeiling ? 255 : 0;
    }
  }
  cv::Mat distance;
  cv::distanceTransform(offPlanes, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const double reach = 4 * PlaneFlatteningOptions().sigmaPixels * kRows / 512.0 + 1;
  int far = 0, near = 0;
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      if (room.surface.at<uchar>(v, u) != kCeiling) continue;
      ASSERT_EQ(hard.logField.at<float>(v, u), 0.f) << u << "," << v;
      if (distance.at<float>(v, u) > reach + 1) {
        ASSERT_EQ(flat.logField.at<float>(v, u), 0.f) << u << "," << v;
        ++far;
      } else if (flat.logField.at<float>(v, u) != 0.f) {
        ++near;
      }
    }
  }
  EXPECT_GT(far, 1000);
  EXPECT_GT(near, 100) << "the walls' field did not fade into the ceiling";
}

// A hole in a plane's mask (unknown normals over part of the ceiling, as real rooms' stereo and
// lamps leave): the sharp field stops at its border, a step in the reflectance that was not in
// the image; the feathered one fades into it. The threads do not change a value.
TEST(PlaneFlattening, FadesIntoAHoleInsteadOfSteppingAtIt) {
  const BoxRoom room = boxRoom(kRows);
  cv::Mat normal = room.normal.clone();
  cv::Mat reflectance(room.depth.size(), CV_32FC3);
  const cv::Vec3f lamp(0.8f, -1.2f, 1.0f);
  auto inHole = [&](int u, int v) {
    const cv::Vec3f d = room.points.at<cv::Vec3f>(v, u) - lamp;
    return room.surface.at<uchar>(v, u) == kCeiling && std::abs(d[0]) < 0.3f &&
           std::abs(d[2]) < 0.3f;
  };
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      const double glow = room.surface.at<uchar>(v, u) == kCeiling
                              ? bump(room.points.at<cv::Vec3f>(v, u), lamp, 0.6, std::log(1.5))
                              : 0.0;
      reflectance.at<cv::Vec3f>(v, u) = cv::Vec3f::all(static_cast<float>(0.5 * std::exp(glow)));
      if (inHole(u, v)) normal.at<cv::Vec3f>(v, u) = cv::Vec3f(0, 0, 0);
    }
  }
  PlaneFlatteningOptions sharp;
  sharp.feather = false;
  auto largestStepAtTheHole = [&](const cv::Mat& out) {
    double largest = 0;
    for (int v = 1; v < kRows - 1; ++v) {
      for (int u = 1; u < 2 * kRows - 1; ++u) {
        if (!inHole(u, v)) continue;
        for (const auto& [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          if (inHole(u + du, v + dv) || room.surface.at<uchar>(v + dv, u + du) != kCeiling)
            continue;
          largest = std::max(largest, std::abs(std::log(double(out.at<cv::Vec3f>(v, u)[0]) /
                                                        out.at<cv::Vec3f>(v + dv, u + du)[0])));
        }
      }
    }
    return largest;
  };
  const PlaneFlattening hard = planeFlattening(reflectance, normal, room.depth, sharp);
  const PlaneFlattening soft = planeFlattening(reflectance, normal, room.depth);
  const double hardStep = largestStepAtTheHole(flattenReflectance(reflectance, hard.logField));
  const double softStep = largestStepAtTheHole(flattenReflectance(reflectance, soft.logField));
  EXPECT_GT(hardStep, 0.15) << "the hole should sit inside the glow";
  EXPECT_LT(softStep, 0.5 * hardStep);
  const PlaneFlattening alone = planeFlattening(reflectance, normal, room.depth, {}, 1);
  const PlaneFlattening three = planeFlattening(reflectance, normal, room.depth, {}, 3);
  EXPECT_EQ(cv::norm(alone.logField, soft.logField, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(three.logField, soft.logField, cv::NORM_INF), 0.0);
}

// Far outliers on a plane (stereo seen through a window: 20 floor pixels at 40x their depth)
// must not widen the offset histogram past the planes' tolerance; NaN normals and depths are
// unknown pixels, not a crash.
TEST(PlaneFlattening, FindsEveryPlaneDespiteOutliersAndNaNs) {
  const BoxRoom room = boxRoom(kRows);
  cv::Mat depth = room.depth.clone(), normal = room.normal.clone();
  int planted = 0;
  for (int v = kRows - 1; v >= 0 && planted < 20; --v) {
    for (int u = 0; u < 2 * kRows && planted < 20; u += 13) {
      if (room.surface.at<uchar>(v, u) != synth::kBoxFloor) continue;
      depth.at<float>(v, u) *= 40;
      ++planted;
    }
  }
  const cv::Mat reflectance(depth.size(), CV_32FC3, cv::Scalar::all(0.5));
  const PlaneFlattening clean = planeFlattening(reflectance, room.normal, room.depth);
  const PlaneFlattening outliers = planeFlattening(reflectance, normal, depth);
  EXPECT_EQ(clean.planes, 6);
  EXPECT_EQ(outliers.planes, 6);
  EXPECT_GT(outliers.planeShare, 0.99);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int u = 0; u < 2 * kRows; u += 7) {
    normal.at<cv::Vec3f>(kRows / 2, u) = cv::Vec3f(nan, nan, nan);
    depth.at<float>(kRows / 3, u) = nan;
  }
  const PlaneFlattening unknown = planeFlattening(reflectance, normal, depth);
  EXPECT_EQ(unknown.planes, 6);
  EXPECT_TRUE(cv::checkRange(unknown.logField));
}

// Bright paint beside a soft shadow on the same wall: the shadow's field spills a little onto
// the lit paint, and dividing it out there would pass 1. The field stops where the brightest
// channel reaches 1, so nothing is clipped (no hue shift) and reflectance x shading is the same
// at every pixel.
TEST(PlaneFlattening, NeverLiftsAChannelPastOneSoTheProductHolds) {
  const BoxRoom room = boxRoom(kRows);
  cv::Mat reflectance(room.depth.size(), CV_32FC3);
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      const double shadow =
          room.surface.at<uchar>(v, u) == kWallPosZ
              ? bump(room.points.at<cv::Vec3f>(v, u), cv::Vec3f(0.f, 0.f, 2.5f), 0.3, -0.7)
              : 0.0;
      const float scale = static_cast<float>(std::exp(shadow));
      reflectance.at<cv::Vec3f>(v, u) = cv::Vec3f(0.995f, 0.5f, 0.3f) * scale;
    }
  }
  const PlaneFlattening flat = planeFlattening(reflectance, room.normal, room.depth);
  const cv::Mat out = flattenReflectance(reflectance, flat.logField);
  const cv::Mat shading(room.depth.size(), CV_32FC3, cv::Scalar(1.5, 1.2, 0.8));
  const cv::Mat shadingOut = unflattenShading(shading, flat.logField);
  double worst = 0, brightest = 0;
  int limited = 0;
  for (int v = 0; v < kRows; ++v) {
    for (int u = 0; u < 2 * kRows; ++u) {
      const cv::Vec3f r = reflectance.at<cv::Vec3f>(v, u);
      const float f = flat.logField.at<float>(v, u);
      if (std::abs(f - std::log(r[0])) < 1e-6f) ++limited;
      for (int c = 0; c < 3; ++c) {
        brightest = std::max(brightest, static_cast<double>(r[c] * std::exp(-f)));
        const double before = r[c] * shading.at<cv::Vec3f>(v, u)[c];
        const double after = out.at<cv::Vec3f>(v, u)[c] * shadingOut.at<cv::Vec3f>(v, u)[c];
        worst = std::max(worst, std::abs(after - before) / before);
      }
    }
  }
  EXPECT_GT(limited, 0) << "the shadow's field should reach the bright paint";
  EXPECT_LE(brightest, 1.0 + 1e-5);
  EXPECT_LT(worst, 1e-5);
}

TEST(PlaneFlattening, KeepsTheProductWithTheShading) {
  cv::Mat reflectance(2, 4, CV_32FC3, cv::Scalar::all(0.3));
  reflectance.at<cv::Vec3f>(0, 0) = cv::Vec3f::all(0.9f);
  cv::Mat shading(2, 4, CV_32FC3, cv::Scalar(2.0, 1.5, 1.0));
  cv::Mat field(2, 4, CV_32F, cv::Scalar(0));
  field.at<float>(0, 1) = 0.4f;
  field.at<float>(1, 2) = -0.5f;
  field.at<float>(0, 0) = -0.5f;  // 0.9 x e^0.5 clips at 1
  const cv::Mat r = flattenReflectance(reflectance, field);
  const cv::Mat s = unflattenShading(shading, field);
  EXPECT_NEAR(r.at<cv::Vec3f>(0, 1)[0], 0.3 * std::exp(-0.4), 1e-6);
  EXPECT_NEAR(r.at<cv::Vec3f>(1, 2)[0], 0.3 * std::exp(0.5), 1e-6);
  EXPECT_EQ(r.at<cv::Vec3f>(0, 0)[0], 1.f);
  for (int v = 0; v < 2; ++v) {
    for (int u = 1; u < 4; ++u) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(r.at<cv::Vec3f>(v, u)[c] * s.at<cv::Vec3f>(v, u)[c],
                    reflectance.at<cv::Vec3f>(v, u)[c] * shading.at<cv::Vec3f>(v, u)[c], 1e-6);
      }
    }
  }
  EXPECT_TRUE(flattenReflectance(cv::Mat(), field).empty());
}

TEST(PlaneFlattening, NamesMismatchedInputs) {
  const BoxRoom room = boxRoom(32);
  const cv::Mat reflectance(room.depth.size(), CV_32FC3, cv::Scalar::all(0.5));
  try {
    planeFlattening(reflectance, room.normal, cv::Mat(16, 32, CV_32F, cv::Scalar(1)));
    FAIL() << "a depth map of another size was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("plane flattening: the depth map is 32x16"),
              std::string::npos)
        << e.what();
  }
  cv::Mat wide;
  room.normal.convertTo(wide, CV_64FC3);
  try {
    planeFlattening(reflectance, wide, room.depth);
    FAIL() << "a double normal map was taken";
  } catch (const Error& e) {
    EXPECT_NE(
        std::string(e.what()).find("the normal map is 64x32 CV_64FC3, expected 64x32 CV_32FC3"),
        std::string::npos)
        << e.what();
  }
  PlaneFlatteningOptions noBlur;
  noBlur.sigmaPixels = 0;
  try {
    planeFlattening(reflectance, room.normal, room.depth, noBlur);
    FAIL() << "sigma 0 was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("plane flattening: sigma 0"), std::string::npos)
        << e.what();
  }
  cv::Mat grey;
  cv::extractChannel(reflectance, grey, 0);
  EXPECT_THROW(planeFlattening(grey, room.normal, room.depth), Error);
  EXPECT_THROW(flattenReflectance(reflectance, cv::Mat(3, 3, CV_32F)), Error);
  EXPECT_THROW(unflattenShading(grey, cv::Mat(grey.size(), CV_32F, cv::Scalar(0))), Error);
}

}  // namespace
}  // namespace rig::refine
