// The PNG encoding of unit normals, shared with the paper's published data.
#include "pipeline/core/normal_codec.h"

#include <algorithm>
#include <cmath>

namespace rig {

cv::Mat encodeNormalPng(const cv::Mat& normals) {
  CV_Assert(normals.type() == CV_32FC3);
  cv::Mat png(normals.size(), CV_8UC3);
  auto encode = [](float m) {
    const float c = std::isfinite(m) ? std::clamp(m, -1.f, 1.f) : 0.f;
    return static_cast<uint8_t>(std::lround((c + 1.f) * 0.5f * 255.f));
  };
  for (int v = 0; v < normals.rows; ++v) {
    const auto* in = normals.ptr<cv::Vec3f>(v);
    auto* out = png.ptr<cv::Vec3b>(v);
    for (int u = 0; u < normals.cols; ++u) {
      const cv::Vec3f n = in[u];
      out[u] = cv::Vec3b(encode(n[2]), encode(-n[1]), encode(-n[0]));
    }
  }
  return png;
}

cv::Mat decodeNormalPng(const cv::Mat& png) {
  CV_Assert(png.type() == CV_8UC3);
  cv::Mat normals(png.size(), CV_32FC3);
  for (int v = 0; v < png.rows; ++v) {
    const auto* in = png.ptr<cv::Vec3b>(v);
    auto* out = normals.ptr<cv::Vec3f>(v);
    for (int u = 0; u < png.cols; ++u) {
      const cv::Vec3f m(in[u][0] / 255.f * 2.f - 1.f, in[u][1] / 255.f * 2.f - 1.f,
                        in[u][2] / 255.f * 2.f - 1.f);
      const cv::Vec3f n(-m[2], -m[1], m[0]);
      const float length = std::sqrt(n.dot(n));
      out[u] = std::fabs(length - 1.f) > kNormalCodeTolerance ? cv::Vec3f(0, 0, 0) : n / length;
    }
  }
  return normals;
}

}  // namespace rig
