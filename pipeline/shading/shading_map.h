// Diffuse shading of every pixel from the near-field light at its own 3D point, fast.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "pipeline/envlight/near_field_light.h"

namespace rig::shading {

// The approximation (chosen by measurement, see pipeline/shading/README.md): illumination maps
// are computed only at a grid of probe pixels, from a block-averaged copy of the point cloud,
// projected to order-2 SH; every pixel blends the SH of its four surrounding probes, weighted by
// image distance and by how far the pixel lies from each probe's tangent plane, and evaluates
// the blend at its own normal. A pixel on no surrounding probe's surface uses a probe of its own
// fine cell.
struct ShadingOptions {
  // Pixels between probes along both axes; 0 = height / 32 (16 at 512x1024), which keeps the
  // probe density per solid angle, and the measured error, the same at every image size.
  int probeSpacing = 0;
  int probeMapHeight = 64;       // each probe's map is probeMapHeight x 2 probeMapHeight
  int lightHeight = 64;          // light cloud block-averaged to this height (at most the input)
  int projectionHeight = 32;     // maps taller than this are area-averaged to it before the SH
                                 // projection (order 2 loses nothing; the average is what a
                                 // coarse texel should show, not its one nearest light)
  float probeOffset = 0.01f;     // probe lifted off its surface by this share of its depth
  float planeTolerance = 0.02f;  // plane distance, as a share of depth, of weight e^-1
  float fallbackWeight = 0.1f;   // below this best plane weight a pixel is a fallback pixel
  // Fallback pixels share one probe per cell this wide; 0 = spacing / 2 (8 at 512x1024: 0.62x
  // the CPU of spacing / 4 on the lrg360 scenes, at -0.2 to +0.9 points of error at the fallback
  // pixels, pipeline/shading/README.md).
  int fallbackCell = 0;
  // How the probes' light is built from the block-averaged capture: its occlusion sheet closes
  // the depth steps (occlusion edges, and surfaces seen at a grazing angle) in the darker side's
  // colour. Off by default (sheetLightsPerEdge 0): 4 brings the shading nearer rig synth's
  // ground truth (fast vs GT 0.226 -> 0.163 relative L1 on seeds 1-6 and big1), but end to end
  // the refined reflectance it was meant for moved by only 0.997 on 35 held-out rooms, short of
  // the 0.995 its rule asked, at twice the stage's time (README.md, "Occlusion sheet").
  envlight::CloudOptions light;
  int threads = 2;
};

struct ShadingStats {
  int probes = 0;          // grid probes evaluated
  int fallbackPixels = 0;  // pixels no grid probe represents
  int fallbackProbes = 0;  // probes computed for them
  int lightCount = 0;      // lights in the block-averaged cloud, its occlusion sheet included
  int sheetLights = 0;     // of which the occlusion sheet's
};

// linearRgb: CV_32FC3 linear radiance (the top image, which is also the light); depth: CV_32F
// radial metres (0 = invalid); normals: CV_32FC3 unit, facing the camera, (0,0,0) = none. All of
// one W = 2H size. Returns CV_32FC3 shading (irradiance / pi, so image = reflectance * shading);
// pixels without depth or normal get 0. Throws rig::Error for mismatched or malformed inputs.
cv::Mat shadingMap(const cv::Mat& linearRgb, const cv::Mat& depth, const cv::Mat& normals,
                   const ShadingOptions& options = {}, ShadingStats* stats = nullptr);

// The light the probes see: linearRgb and depth averaged over f x f blocks (valid pixels only),
// f the largest divisor of the height with height / f >= lightHeight.
envlight::NearFieldLight blockAveragedLight(const cv::Mat& linearRgb, const cv::Mat& depth,
                                            int lightHeight,
                                            const envlight::CloudOptions& cloud = {});

// Where the map of a surface point is taken: lifted by `offset` x depth along its normal, or,
// when that lands behind the light's own surface, pulled towards the camera instead; always a
// point light.illuminationMap() accepts.
Eigen::Vector3d probePoint(const envlight::NearFieldLight& light, const Eigen::Vector3f& point,
                           const Eigen::Vector3f& normal, float offset = 0.01f);

}  // namespace rig::shading
