// The mirror image of the room in a glossy floor, estimated from the stereo pair and the depth,
// so that it can be taken out of the image before reflectance is estimated.
//
// A varnished or polished floor reflects the room, most strongly at grazing angles (Fresnel).
// The Lambertian model of the rest of the pipeline (image = reflectance x shading) has no place
// for that light, so it becomes paint: on lrg360's bedroom half of the floor's brightness is
// such a reflection (ground-truth albedo x our shading explains 4 % of the floor's variance, with
// the mirror image below added 53-65 %) and the floor came out 47 % too light.
#pragma once

#include <opencv2/core.hpp>

namespace rig::shading {

struct FloorReflectionOptions {
  // Multiplies the fitted gain; 0 = nothing is removed (and nothing is computed).
  float strength = 1.f;
  // Gaussian blur of the mirror image, in pixels at 512 rows (scaled with the height): the
  // gloss's blur and our depth's error together.
  float blurPixels = 8.f;
  float fresnelF0 = 0.04f;      // Schlick's reflectance at normal incidence (varnish, n ~ 1.5)
  float planeTolerance = 0.1f;  // metres from the floor plane that still count as floor
  // The fit leaves out floor pixels this close (pixels at 512 rows) to the floor's edge, where
  // the cameras see past objects differently (parallax) as they do in the objects' reflection.
  float edgeMarginPixels = 8.f;
  // The mirror image is traced at most at this height (it is blurred anyway), then enlarged.
  int traceHeight = 256;
  int threads = 2;
};

struct FloorReflection {
  cv::Mat reflection;         // CV_32FC3 linear, what is taken out of the image; 0 off the floor
  cv::Mat floor;              // CV_8U, non-zero on the floor pixels
  double floorHeight = 0;     // metres below the camera, 0 when no floor was found
  double gain = 0;            // k of top - bottom ~ k (Mt - Mb) on the floor (after `strength`)
  double reflectedShare = 0;  // share of the floor's top image the reflection accounts for
};

// top, bottom: CV_32FC3 linear images of the rectified pair (the bottom camera at (0, baseline,
// 0)); depth: CV_32F radial metres from the top camera (0 = none); normals: CV_32FC3 unit
// normals facing the camera (only used to find the floor). The floor is the most common height
// of upward-facing points, and must lie at least 0.2 m below the bottom camera. For each floor
// pixel, and for each camera, the view ray is mirrored in that plane and marched through the depth
// map until it passes behind a surface, whose top image is what the floor reflects there; it is
// weighted by Schlick's Fresnel term and blurred within the floor: the mirror images Mt and Mb. The
// gain k comes from what the two cameras see differently: the floor's diffuse light is the same
// from both, its reflection is not, so top - bottom (warped onto the top through the floor plane) ~
// k (Mt - Mb), by least squares. Unlike a fit of the image itself, this cannot take shading the
// light model misses, or a rug, for a reflection: checked in python on 10 matte rig synth rooms,
// |k| < 0.11 (reflected share 0.00); on 5 glossy ones 0.9-4.7 (shares 0.06-0.24). Returns an empty
// reflection (gain 0) when there is no floor or k <= 0. Throws rig::Error for malformed inputs.
FloorReflection estimateFloorReflection(const cv::Mat& top, const cv::Mat& bottom, double baseline,
                                        const cv::Mat& depth, const cv::Mat& normals,
                                        const FloorReflectionOptions& options = {});

// image - reflection, no lower than 0 (reflection may be empty: then a copy of image).
cv::Mat removeReflection(const cv::Mat& image, const cv::Mat& reflection);

}  // namespace rig::shading
