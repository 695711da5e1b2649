// RN-Net on a panorama and its mirror image, averaged (see run_mirrored.h).
#include "pipeline/rnnet/run_mirrored.h"

#include "pipeline/rnnet/run_scaled.h"

namespace rig::rnnet {

cv::Mat mirrorNormals(const cv::Mat& normal) {
  cv::Mat mirrored;
  cv::flip(normal, mirrored, 1);
  mirrored = mirrored.reshape(1, normal.rows * normal.cols);
  mirrored.col(0) *= -1.0;
  return mirrored.reshape(3, normal.rows);
}

Prediction runMirrorAveraged(const Model& model, const cv::Mat& rgb, const cv::Mat& depth,
                             const RunOptions& options, int height) {
  const Prediction direct = runAtHeight(model, rgb, depth, options, height);
  cv::Mat mirroredRgb, mirroredDepth;
  cv::flip(rgb, mirroredRgb, 1);
  cv::flip(depth, mirroredDepth, 1);
  RunOptions mirroredOptions = options;
  if (!options.baseNormals.empty())
    mirroredOptions.baseNormals = mirrorNormals(options.baseNormals);
  const Prediction mirrored =
      runAtHeight(model, mirroredRgb, mirroredDepth, mirroredOptions, height);

  Prediction result;
  cv::Mat reflectanceBack;
  cv::flip(mirrored.reflectance, reflectanceBack, 1);
  cv::addWeighted(direct.reflectance, 0.5, reflectanceBack, 0.5, 0.0, result.reflectance);
  cv::Mat normalSum = direct.normal + mirrorNormals(mirrored.normal);
  for (int v = 0; v < normalSum.rows; ++v) {
    auto* row = normalSum.ptr<cv::Vec3f>(v);
    for (int u = 0; u < normalSum.cols; ++u) {
      const float length = static_cast<float>(cv::norm(row[u]));
      // Opposite normals (never seen in practice) would cancel: keep the direct run's then.
      row[u] = length > 1e-6f ? row[u] / length : direct.normal.at<cv::Vec3f>(v, u);
    }
  }
  result.normal = normalSum;
  return result;
}

}  // namespace rig::rnnet
