// Looking up an equirect map in a direction, bilinearly, across the seam.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace rig::envlight {

// map: CV_32FC3. Bilinear between the four texel centres around the direction; columns wrap
// across the +-180 deg seam, rows clamp at the poles. direction need not be unit length.
Eigen::Vector3f sampleMap(const cv::Mat& map, const Eigen::Vector3d& direction);

}  // namespace rig::envlight
