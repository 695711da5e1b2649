// Tests of equirect resampling by a 3D rotation.
#include "pipeline/core/rotate.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "pipeline/core/equirect.h"

namespace rig {
namespace {

// A smooth test image: a function of the direction, so it is continuous across seam and poles.
cv::Mat smoothSphereImage(int width, int height) {
  const Equirect grid(width, height);
  cv::Mat image(height, width, CV_32FC3);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      image.at<cv::Vec3f>(v, u) =
          cv::Vec3f(0.5f + 0.5f * static_cast<float>(std::sin(3 * d.x() + d.y())),
                    0.5f + 0.5f * static_cast<float>(d.y() * d.z()),
                    0.5f + 0.4f * static_cast<float>(std::cos(2 * d.z())));
    }
  }
  return image;
}

TEST(RotateEquirect, IdentityKeepsImage) {
  const cv::Mat image = smoothSphereImage(128, 64);
  const cv::Mat same = rotateEquirect(image, Eigen::Matrix3d::Identity());
  EXPECT_LT(cv::norm(same, image, cv::NORM_INF), 1e-5);
}

TEST(RotateEquirect, RotatedImageSamplesRotatedDirection) {
  const Equirect grid(256, 128);
  const cv::Mat image = smoothSphereImage(256, 128);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const cv::Mat rotated = rotateEquirect(image, r);
  // J(d) = I(R^T d): compare against the analytic function at R^T d.
  const cv::Mat reference = [&] {
    cv::Mat ref(128, 256, CV_32FC3);
    for (int v = 0; v < 128; ++v)
      for (int u = 0; u < 256; ++u) {
        const Eigen::Vector3d d = r.transpose() * grid.direction(u, v);
        ref.at<cv::Vec3f>(v, u) =
            cv::Vec3f(0.5f + 0.5f * static_cast<float>(std::sin(3 * d.x() + d.y())),
                      0.5f + 0.5f * static_cast<float>(d.y() * d.z()),
                      0.5f + 0.4f * static_cast<float>(std::cos(2 * d.z())));
      }
    return ref;
  }();
  EXPECT_LT(cv::norm(rotated, reference, cv::NORM_L1) / (rotated.total() * 3), 2e-3);
}

TEST(RotateEquirect, RotationThenInverseReturnsImage) {
  const cv::Mat image = smoothSphereImage(512, 256);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
  const cv::Mat back = rotateEquirect(rotateEquirect(image, r), r.transpose());
  // Two bilinear resamplings of a smooth image: measured mean error 5.6e-5, max 7.2e-4.
  const double meanError = cv::norm(back, image, cv::NORM_L1) / (image.total() * 3);
  const double maxError = cv::norm(back, image, cv::NORM_INF);
  EXPECT_LT(meanError, 2e-4);
  EXPECT_LT(maxError, 3e-3);
  RecordProperty("mean_abs_error", std::to_string(meanError));
  RecordProperty("max_abs_error", std::to_string(maxError));
}

TEST(RotateEquirect, YawIsAColumnShift) {
  cv::Mat image(32, 64, CV_32F);
  cv::randu(image, 0, 1);
  // A yaw of 90 degrees is an exact shift by W/4 columns (nearest-neighbour keeps values).
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const cv::Mat shifted = rotateEquirect(image, yaw, cv::INTER_NEAREST);
  int shift = -1;
  for (int s = 0; s < 64 && shift < 0; ++s) {
    bool same = true;
    for (int v = 0; v < 32 && same; ++v)
      for (int u = 0; u < 64 && same; ++u)
        same = shifted.at<float>(v, u) == image.at<float>(v, (u + s) % 64);
    if (same) shift = s;
  }
  EXPECT_TRUE(shift == 16 || shift == 48) << shift;
}

}  // namespace
}  // namespace rig
