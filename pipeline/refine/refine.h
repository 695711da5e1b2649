// Joint refinement of reflectance and shading: I ~ s R.S with TV on R and smooth S.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace rig::refine {

// Minimises, per RGB channel, over R in [0, 1], S and the scale s:
//   E = |I - s R.S|^2 + lambdaReflectance |grad R|_1 + lambdaShading |grad S|^2
//       + pull (|R - R0|^2 + |S - S0|^2)
// (sums over pixels and channels; forward differences, wrapping across the seam, none past the
// last row). The image is first scaled so that its mean max-channel value over the data pixels is
// 0.5 (the range the weights are meant for) and S0 scaled by least squares so that R0.S0 matches
// it; the energy is in those units. Block-coordinate descent, each outer iteration: s in closed
// form; R by diagonally preconditioned Chambolle-Pock on the TV-L1 problem (warm-started duals),
// kept only if the energy went down; S by Jacobi-preconditioned conjugate gradients on its
// quadratic (which never increases it). It starts from the same problem solved at half size when
// that, upsampled, has a lower energy than R0, S0. So the energy never increases from one outer
// iteration to the next.
struct RefineOptions {
  float lambdaReflectance = 0.1f;  // lambda1
  float lambdaShading = 10.f;      // lambda2
  float pull = 0.5f;  // mu: measured best of 0.1-2 on rig synth rooms (pipeline/refine/README.md)
  // Half-resolution levels solved first (with lambda1 / 2 and lambda2 / 4, the fine energy per
  // coarse pixel), each upsampled as the start of the next finer one when that lowers its
  // energy; 0 = start at full resolution from R0, S0.
  // Measured on 3 lrg360/rig synth scenes at 512x1024 end to end: 1 level with 1 + 2 x (25, 8)
  // took 0.80x the CPU of the default, at -0.2 % to +1.9 % energy and -0.7 % to +3.9 % refined
  // sMSE (pipeline/refine/README.md), so the default stays at full size.
  int coarseLevels = 0;
  int coarseOuterIterations = 1;  // outer iterations on each coarse level
  // At full resolution: outer iterations, Chambolle-Pock steps per outer iteration, conjugate-
  // gradient steps per outer iteration and channel.
  int outerIterations = 3;
  int tvIterations = 25;
  int cgIterations = 8;
  // Pixels brighter (max channel) than brightClip x the median are light sources or highlights,
  // which R.S cannot explain: they are left out of the data term (their R and S follow the
  // priors).
  float brightClip = 8.f;
  // Pixels whose image (max channel) is more than unexplainedClip x what the start R0.S0
  // predicts there carry light the Lambertian model of the start has no place for: a glossy
  // floor's mirror image of a bright window, a sun patch the light model does not know. They
  // leave the data term too, so their R and S follow the priors (TV and the pull towards the
  // start) instead of taking that light as paint. 0 = off here; `rig process` uses 1.5 on the
  // floors (pipelineRefineOptions, pipeline/refine/README.md).
  float unexplainedClip = 0.f;
  // Where the clip applies: CV_8U of the image's size, non-zero pixels only; empty = everywhere.
  cv::Mat unexplainedWhere;
  float tvStepBalance = 1.f;  // primal step 1/(4c), dual step c/2 (tau sigma |K|^2 <= 1)
  int threads = 2;
};

struct RefineResult {
  cv::Mat reflectance;         // CV_32FC3 in [0, 1]
  cv::Mat shading;             // CV_32FC3 in the image's units: image ~ reflectance . shading
  double scale = 1;            // s of the normalised problem
  std::vector<double> energy;  // energy[0] at the start, then after each outer iteration
  double dataShare = 1;        // share of the pixels in the data term (not clipped as too bright)
};

// image: CV_32FC3 linear RGB; reflectance0, shading0: CV_32FC3 of the same size (shading0 in
// any units, only its shape matters). Throws rig::Error for mismatched sizes or types, a black
// image or a shading0 that cannot explain it (R0.S0 all zero).
RefineResult refineIntrinsics(const cv::Mat& image, const cv::Mat& reflectance0,
                              const cv::Mat& shading0, const RefineOptions& options = {});

}  // namespace rig::refine
