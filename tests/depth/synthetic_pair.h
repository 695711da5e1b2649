// A ray-traced test scene for the depth tests: a textured box room with a sphere, seen by the rig.
#pragma once

#include <opencv2/core.hpp>

namespace rig::depth::testing {

struct SyntheticPair {
  cv::Mat top, bottom;  // CV_8UC3 RGB
  cv::Mat depth;        // CV_32F radial metres from the top camera
  cv::Mat occluded;     // CV_8U, 255 where the top pixel's point is hidden from the bottom camera
};

// A box room around the camera with a sphere in front of one wall, its surfaces carrying a
// procedural 3D texture, rendered for the top camera at the origin and the bottom camera at
// (0, baseline, 0) (DESIGN.md), `height` rows, width 2 x height. `sphere` = false leaves the
// room empty.
SyntheticPair renderSyntheticPair(int height, double baseline, bool sphere = true);

}  // namespace rig::depth::testing
