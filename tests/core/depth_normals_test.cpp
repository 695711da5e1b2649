// Normals from depth on surfaces whose normals are known in closed form.
#include "pipeline/core/depth_normals.h"

#include <cmath>

#include <gtest/gtest.h>

#include "pipeline/core/equirect.h"
#include "pipeline/core/error.h"

namespace rig {
namespace {

double angleDegrees(const cv::Vec3f& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d x(a[0], a[1], a[2]);
  return std::acos(std::clamp(x.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(DepthNormals, SphereAroundTheCameraFacesTheCentre) {
  const cv::Mat depth(64, 128, CV_32F, cv::Scalar(3.f));
  const cv::Mat normals = normalsFromDepth(depth);
  const Equirect grid = Equirect::of(depth);
  double worst = 0;
  for (int v = 4; v < 60; ++v) {
    for (int u = 0; u < 128; ++u) {
      worst = std::max(worst, angleDegrees(normals.at<cv::Vec3f>(v, u), -grid.direction(u, v)));
    }
  }
  // One-sided differences tilt by half a pixel step: 2.8 deg at 64 rows.
  EXPECT_LT(worst, 3.0);
}

TEST(DepthNormals, PlaneInFrontHasOneNormalAndEdgesDoNotBend) {
  const int h = 64, w = 128;
  const Equirect grid(w, h);
  cv::Mat depth(h, w, CV_32F, cv::Scalar(0.f));
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      // Plane z = 2 in front, a far sphere (r = 8) elsewhere: an occlusion edge between them.
      depth.at<float>(v, u) = d.z() > 0.3 ? static_cast<float>(2.0 / d.z()) : 8.f;
    }
  }
  const cv::Mat normals = normalsFromDepth(depth);
  int checked = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d d = grid.direction(u, v);
      if (d.z() > 0.3) {
        // Every plane pixel, including those on the edge of the plane.
        EXPECT_LT(angleDegrees(normals.at<cv::Vec3f>(v, u), Eigen::Vector3d(0, 0, -1)), 1.0)
            << u << "," << v;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(DepthNormals, InvalidDepthGivesNoNormalAndBadInputThrows) {
  cv::Mat depth(32, 64, CV_32F, cv::Scalar(2.f));
  depth.at<float>(10, 10) = 0.f;
  const cv::Mat normals = normalsFromDepth(depth);
  EXPECT_EQ(normals.at<cv::Vec3f>(10, 10), cv::Vec3f(0, 0, 0));
  EXPECT_GT(cv::norm(normals.at<cv::Vec3f>(10, 11)), 0.99);
  EXPECT_THROW(normalsFromDepth(cv::Mat(32, 32, CV_32F, cv::Scalar(1.f))), Error);
  EXPECT_THROW(normalsFromDepth(cv::Mat(32, 64, CV_64F, cv::Scalar(1.0))), Error);
}

}  // namespace
}  // namespace rig
