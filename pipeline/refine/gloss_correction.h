// Gloss correction of the refined reflectance from what the two cameras see differently.
//
// RN-Net and the refinement see one camera and a Lambertian model, so light that a glossy
// surface reflects (black lacquer, a varnished floor) is read as lighter paint. A glossy
// surface looks different from the bottom camera 20 cm lower, paint does not: the bottom image
// warped into the top's view through our depth disagrees with the top there. A small per-pixel
// MLP (8-16-16-1, tanh; weights fitted by tools/shading/fit_gloss_corrector.py on 24 rig synth
// rooms outside the sets it was chosen and scored on) turns that disagreement, our depth's edges
// (where warp errors mimic it), the image's texture and the image's and reflectance's log luminance
// into a factor on the sRGB reflectance. Measured end to end in pipeline/refine/README.md ("Gloss
// correction").
#pragma once

#include <opencv2/core.hpp>

namespace rig::refine {

struct GlossCorrection {
  cv::Mat factor;            // CV_32F, on the sRGB reflectance; its median over the image is 1
  double darkenedShare = 0;  // share of pixels whose factor is below 0.9
  double meanFactor = 1;
};

// The eight per-pixel features, CV_32FC(8), in the order the MLP takes them: the disagreement
// |top - bottom warped| / top (luminance, blurred) as is and with a +-1 px search, both again
// blurred wide (each clipped at 2); our log depth's local range (clipped at 3); the spread of the
// image's log luminance; the image's and the reflectance's log luminance minus their medians.
// Pixel scales are those at 512 rows, scaled with the image height.
cv::Mat glossFeatures(const cv::Mat& topLinear, const cv::Mat& bottomLinear, const cv::Mat& depth,
                      const cv::Mat& reflectanceSrgb, double baselineMetres, int threads = 2);

// topLinear, bottomLinear: CV_32FC3 linear RGB of the two cameras; depth: CV_32F radial metres
// of the top camera; reflectanceSrgb: CV_32FC3 sRGB in [0, 1]; all the same size, W = 2H.
// baselineMetres: the bottom camera at (0, baseline, 0) of the top camera's frame. Throws
// rig::Error naming what is wrong for other sizes or types or a baseline that is not positive.
// The result does not depend on the thread count.
GlossCorrection glossCorrection(const cv::Mat& topLinear, const cv::Mat& bottomLinear,
                                const cv::Mat& depth, const cv::Mat& reflectanceSrgb,
                                double baselineMetres, int threads = 2);

// The weights' checkpoint (gloss_corrector_weights.h), for the manifest.
const char* glossWeightsSource();

// min(1, reflectance in sRGB x factor), returned as linear RGB (CV_32FC3) like its input.
cv::Mat applyGlossCorrection(const cv::Mat& reflectanceLinear, const cv::Mat& factor,
                             int threads = 2);

}  // namespace rig::refine
