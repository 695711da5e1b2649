// Resampling an equirect image by a 3D rotation of the scene.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace rig {

// Returns J with J(d) = I(R^T d): the image a camera would see if the scene were rotated by R
// (equivalently, a camera rotated by R^T). Columns wrap around the +-180 degree seam; rows
// reflect over the poles. Any channel count and depth cv::remap supports.
cv::Mat rotateEquirect(const cv::Mat& image, const Eigen::Matrix3d& rotation,
                       int interpolation = cv::INTER_LINEAR);

// The remap tables of rotateEquirect, for callers that apply one rotation to many images.
// Coordinates address the image padded by `pad` columns on each side (see padForRemap()).
void rotationMaps(int width, int height, const Eigen::Matrix3d& rotation, cv::Mat& mapU,
                  cv::Mat& mapV);
// Pads an equirect image with wrapped columns (and reflected rows across the poles) so that
// cv::remap interpolates across the seam. The maps of rotationMaps() address this padded image.
cv::Mat padForRemap(const cv::Mat& image);
constexpr int kRemapPad = 2;

}  // namespace rig
