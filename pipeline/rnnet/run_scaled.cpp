// RN-Net run at a reduced size (see run_scaled.h).
#include "pipeline/rnnet/run_scaled.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace rig::rnnet {

cv::Mat reduceDepth(const cv::Mat& depth, const cv::Size& size) {
  // Holes (0) must not pull the mean towards the camera: average only valid samples and keep a
  // hole where less than half of the footprint was valid.
  const cv::Mat valid = depth > 0.f;
  cv::Mat validF, sum, weight;
  valid.convertTo(validF, CV_32F, 1.0 / 255.0);
  cv::resize(depth.mul(validF), sum, size, 0, 0, cv::INTER_AREA);
  cv::resize(validF, weight, size, 0, 0, cv::INTER_AREA);
  cv::Mat reduced(size, CV_32FC1);
  for (int v = 0; v < size.height; ++v) {
    const float* s = sum.ptr<float>(v);
    const float* w = weight.ptr<float>(v);
    float* out = reduced.ptr<float>(v);
    for (int u = 0; u < size.width; ++u) out[u] = w[u] >= 0.5f ? s[u] / w[u] : 0.f;
  }
  return reduced;
}

cv::Mat enlargeNormals(const cv::Mat& normal, const cv::Size& size) {
  cv::Mat enlarged;
  cv::resize(normal, enlarged, size, 0, 0, cv::INTER_LINEAR);
  for (int v = 0; v < enlarged.rows; ++v) {
    auto* row = enlarged.ptr<cv::Vec3f>(v);
    for (int u = 0; u < enlarged.cols; ++u) {
      const float length = static_cast<float>(cv::norm(row[u]));
      if (length > 1e-6f) row[u] /= length;
    }
  }
  return enlarged;
}

Prediction runAtHeight(const Model& model, const cv::Mat& rgb, const cv::Mat& depth,
                       const RunOptions& options, int height) {
  if (height <= 0 || height >= rgb.rows) return model.run(rgb, depth, options);
  const cv::Size full = rgb.size();
  const cv::Size reduced(2 * height, height);
  cv::Mat smallRgb;
  cv::resize(rgb, smallRgb, reduced, 0, 0, cv::INTER_AREA);
  RunOptions smallOptions = options;
  if (!options.baseNormals.empty()) {
    cv::Mat base;
    cv::resize(options.baseNormals, base, reduced, 0, 0, cv::INTER_AREA);
    smallOptions.baseNormals = enlargeNormals(base, reduced);  // renormalises the averages
  }
  const Prediction small = model.run(smallRgb, reduceDepth(depth, reduced), smallOptions);
  Prediction result;
  cv::resize(small.reflectance, result.reflectance, full, 0, 0, cv::INTER_LINEAR);
  result.normal = enlargeNormals(small.normal, full);
  return result;
}

}  // namespace rig::rnnet
