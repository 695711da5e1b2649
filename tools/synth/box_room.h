// An analytic box room around the camera, for tests and benchmarks that need exact geometry of
// known planes without a render: walls at x = +-2 m and z = +-2.5 m, the floor 1.5 m below the
// camera, the ceiling 1.2 m above (camera frame of DESIGN.md: y down).
#pragma once

#include <opencv2/core.hpp>

namespace rig::synth {

enum BoxSurface { kWallPosX, kWallNegX, kWallPosZ, kWallNegZ, kBoxFloor, kBoxCeiling };

struct BoxRoom {
  cv::Mat depth;    // CV_32F radial metres
  cv::Mat normal;   // CV_32FC3 exact unit normals facing the camera
  cv::Mat surface;  // CV_8U BoxSurface each pixel sees
  cv::Mat points;   // CV_32FC3 depth x direction
};

// The room seen from the camera as a rows x 2 rows equirect.
BoxRoom boxRoom(int rows);

}  // namespace rig::synth
