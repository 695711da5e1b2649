// RN-Net run twice, on the panorama and on its mirror image, and the two predictions averaged
// (test-time augmentation with the flip the nets were trained with).
#pragma once

#include <opencv2/core.hpp>

#include "pipeline/rnnet/model.h"

namespace rig::rnnet {

// Mirroring an equirect about its centre column maps longitude to -longitude, i.e. reflects the
// scene about the camera's x = 0 plane: columns reverse and normals' x flips. Both runs go
// through runAtHeight (run_scaled.h) at `height`; the mirrored run's outputs are mirrored back
// and averaged with the first (reflectance linearly, normals as vectors then renormalised), so
// the result is exactly mirror-equivariant. Why: the two runs' errors are partly independent
// (the net is not mirror-symmetric), and their mean is closer to the truth. Measured with the
// v4 int8 net on lrg360 at 256x512 with ground-truth depth (coarse sMSE full): bedroom 0.02236 ->
// 0.02217, classroom 0.00924 -> 0.00891; end to end in the README. Costs a second net run.
Prediction runMirrorAveraged(const Model& model, const cv::Mat& rgb, const cv::Mat& depth,
                             const RunOptions& options, int height);

// The mirror image of a camera-frame normal map (columns reversed, x negated), exposed for tests.
cv::Mat mirrorNormals(const cv::Mat& normal);

}  // namespace rig::rnnet
