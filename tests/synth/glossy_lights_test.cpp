// Emitters in glossy reflections: exact lobe coverage, occlusion, and a smooth rendered highlight
// that keeps the energy of the (speckled) ray-sampled one.
#include "tools/synth/glossy_lights.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tools/synth/lightmap.h"
#include "tools/synth/renderer.h"

namespace rig::synth {
namespace {

// Share of a fine grid of lobe directions whose ray hits the emitter: what the renderer's
// jittered rays estimate.
double sampledCoverage(const Primitive& emitter, const GlossLobe& lobe) {
  constexpr int kGrid = 300;
  int hits = 0;
  for (int j = 0; j < kGrid; ++j) {
    for (int i = 0; i < kGrid; ++i) {
      const double u = ((i + 0.5) / kGrid * 2.0 - 1.0) * lobe.halfWidth;
      const double v = ((j + 0.5) / kGrid * 2.0 - 1.0) * lobe.halfWidth;
      const Eigen::Vector3d direction =
          (lobe.frame.col(2) + u * lobe.frame.col(0) + v * lobe.frame.col(1)).normalized();
      if (intersect(emitter, {lobe.origin, direction}, 1e-6, 1e30)) ++hits;
    }
  }
  return static_cast<double>(hits) / (kGrid * kGrid);
}

// A lobe at the origin looking along +z with the given half width.
GlossLobe lobeAlongZ(double halfWidth) {
  GlossLobe lobe;
  lobe.normal = Eigen::Vector3d(0, 0, 1);
  lobe.halfWidth = halfWidth;
  return lobe;
}

Primitive globe(const Eigen::Vector3d& centre, double radius, float radiance) {
  Primitive p;
  p.shape = Shape::Sphere;
  p.centre = centre;
  p.half = Eigen::Vector3d::Constant(radius);
  p.emission = Eigen::Vector3f::Constant(radiance);
  return p;
}

Primitive panel(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, double halfX,
                double halfY, float radiance) {
  Primitive p;
  p.shape = Shape::Quad;
  p.centre = centre;
  p.rotation = frameFromNormal(normal, Eigen::Vector3d::UnitX());
  p.half = Eigen::Vector3d(halfX, halfY, 0);
  p.emission = Eigen::Vector3f::Constant(radiance);
  return p;
}

TEST(GlossyLights, CoverageIsTheShareOfLobeRaysThatHitTheEmitter) {
  const GlossLobe lobe = lobeAlongZ(0.15);
  // Quads: inside the lobe, across its edge, tilted, seen edge-on-ish, outside.
  const Primitive quads[] = {
      panel({0.05, 0.0, 2.0}, {0, 0, -1}, 0.1, 0.05, 1.f),
      panel({0.3, 0.1, 2.0}, {0, 0, -1}, 0.2, 0.1, 1.f),
      panel({0.0, 0.2, 1.5}, Eigen::Vector3d(0, 1, -1).normalized(), 0.4, 0.3, 1.f),
      panel({-0.1, 0.0, 1.0}, Eigen::Vector3d(1, 0, -0.15).normalized(), 0.5, 0.5, 1.f),
      panel({2.0, 0.0, 2.0}, {0, 0, -1}, 0.1, 0.1, 1.f)};
  for (const Primitive& quad : quads) {
    EXPECT_NEAR(lobeCoverage(quad, lobe), sampledCoverage(quad, lobe), 0.004);
  }
  EXPECT_EQ(lobeCoverage(quads[4], lobe), 0.0);
  EXPECT_GT(lobeCoverage(quads[1], lobe), 0.05);
  // Spheres: the 16-gon outline is within a few percent of the circle's area.
  for (const Primitive& sphere :
       {globe({0.0, 0.0, 2.0}, 0.08, 1.f), globe({0.25, -0.1, 1.5}, 0.12, 1.f),
        globe({0.0, 0.0, 0.5}, 0.3, 1.f)}) {
    const double sampled = sampledCoverage(sphere, lobe);
    ASSERT_GT(sampled, 0.01);
    EXPECT_NEAR(lobeCoverage(sphere, lobe), sampled, 0.03 * sampled + 0.002);
  }
}

TEST(GlossyLights, AnOccluderHidesTheEmitterAndOthersStillCount) {
  Scene scene;
  scene.objects.emplace_back();
  const int lamp = scene.addPrimitive(globe({0.0, 0.0, 2.0}, 0.08, 10.f));
  const int window = scene.addPrimitive(panel({0.3, 0.0, 3.0}, {0, 0, -1}, 0.1, 0.1, 4.f));
  scene.lights = {{"lamp", lamp}, {"window", window}};
  Primitive blocker;
  blocker.shape = Shape::Box;
  blocker.centre = Eigen::Vector3d(0.0, 0.0, 1.0);
  blocker.half = Eigen::Vector3d(0.06, 0.06, 0.01);  // covers the lamp, not the window's corner
  scene.finalize();
  const GlossLobe lobe = lobeAlongZ(0.1);
  const float open = emittersInLobe(scene, lobe).x();
  const double expected = 10.0 * lobeCoverage(scene.primitives[lamp], lobe) +
                          4.0 * lobeCoverage(scene.primitives[window], lobe);
  EXPECT_NEAR(open, expected, 1e-4 * expected);

  scene.addPrimitive(blocker);
  scene.finalize();
  const float shaded = emittersInLobe(scene, lobe).x();
  EXPECT_LT(shaded, open - 10.0 * 0.9 * lobeCoverage(scene.primitives[lamp], lobe));
  EXPECT_GT(shaded, 0.f) << "the window beside the blocker still shows";
}

// A glossy floor under a small lamp globe and a ceiling panel, seen from 1.3 m above it.
struct GlossyFloorRoom {
  Scene scene;
  std::unique_ptr<LightMap> lights;

  GlossyFloorRoom() {
    Material floor;
    floor.base = Eigen::Vector3d::Constant(0.3);
    floor.specular = 0.04;
    floor.gloss = 0.9;
    floor.glossBlur = 0.15;
    const int material = scene.addMaterial(floor);
    scene.objects.emplace_back();
    Primitive ground = panel({0.0, 1.3, 0.0}, {0, -1, 0}, 4.0, 4.0, 0.f);
    ground.material = material;
    scene.addPrimitive(ground);
    Primitive lamp = globe({0.4, -0.3, 1.6}, 0.08, 15.f);
    lamp.material = material;
    scene.lights.push_back({"lamp", scene.addPrimitive(lamp)});
    Primitive ceiling = panel({-1.0, -1.4, -1.0}, {0, 1, 0}, 0.5, 0.3, 6.f);
    ceiling.material = material;
    scene.lights.push_back({"ceiling panel", scene.addPrimitive(ceiling)});
    scene.finalize();
    LightMapSettings settings;
    settings.roomTexel = 0.1;
    settings.gatherDirections = 16;
    settings.bounces = 0;
    lights = std::make_unique<LightMap>(scene, settings);
  }

  // The specular part of the floor (radiance minus reflectance x shading), lower half only.
  cv::Mat specular(int supersample, bool integrate) const {
    RenderSettings settings;
    settings.supersample = supersample;
    settings.integrateEmitters = integrate;
    const EquirectLayers layers =
        renderEquirect(scene, *lights, CameraView{}, Equirect(256, 128), settings, false);
    cv::Mat diffuse = layers.reflectance.mul(layers.shading), out;
    cv::Mat(layers.radiance - diffuse).rowRange(64, 128).copyTo(out);
    cv::extractChannel(out, out, 0);
    return out;
  }
};

// Mean absolute difference from the 3x3 median, relative to the mean: speckle.
double speckle(const cv::Mat& image) {
  cv::Mat median, difference;
  cv::medianBlur(image, median, 3);
  cv::absdiff(image, median, difference);
  return cv::mean(difference)[0] / cv::mean(image)[0];
}

TEST(GlossyLights, RenderedHighlightsAreSmoothAndKeepTheirEnergy) {
  const GlossyFloorRoom room;
  const cv::Mat integrated = room.specular(2, true);
  const cv::Mat sampled = room.specular(2, false);
  const cv::Mat reference = room.specular(12, false);  // 144 rays a pixel: the energy reference
  const double total = cv::sum(integrated)[0], expected = cv::sum(reference)[0];
  EXPECT_NEAR(total, expected, 0.05 * expected);
  EXPECT_NEAR(cv::sum(sampled)[0], expected, 0.05 * expected);
  const double smooth = speckle(integrated), speckled = speckle(sampled);
  EXPECT_LT(smooth, 0.05) << "measured 0.012; the rays alone 0.34";
  EXPECT_LT(smooth, speckled / 4.0) << "smooth " << smooth << ", speckled " << speckled;
}

}  // namespace
}  // namespace rig::synth
