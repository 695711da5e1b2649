// Bilinear map look-up: exact at texel centres, interpolating across the seam.
#include "pipeline/envlight/map_sampling.h"

#include <gtest/gtest.h>

#include "pipeline/core/equirect.h"

namespace rig::envlight {
namespace {

TEST(MapSampling, TexelCentresReturnTheTexel) {
  cv::Mat map(16, 32, CV_32FC3);
  cv::randu(map, 0.f, 1.f);
  const Equirect grid = Equirect::of(map);
  for (int v = 0; v < 16; v += 3) {
    for (int u = 0; u < 32; u += 5) {
      const Eigen::Vector3f s = sampleMap(map, grid.direction(u, v) * 3.0);
      const cv::Vec3f t = map.at<cv::Vec3f>(v, u);
      EXPECT_NEAR(s.x(), t[0], 1e-5);
      EXPECT_NEAR(s.y(), t[1], 1e-5);
      EXPECT_NEAR(s.z(), t[2], 1e-5);
    }
  }
}

TEST(MapSampling, InterpolatesAcrossTheSeam) {
  cv::Mat map(16, 32, CV_32FC3, cv::Scalar::all(0));
  map.col(0).setTo(cv::Scalar(1, 1, 1));
  map.col(31).setTo(cv::Scalar(3, 3, 3));
  const Equirect grid = Equirect::of(map);
  // Halfway between column 31 and column 0: the seam direction (-z).
  const Eigen::Vector3f s = sampleMap(map, grid.direction(-0.5, 7));
  EXPECT_NEAR(s.x(), 2.0, 1e-4);
}

}  // namespace
}  // namespace rig::envlight
