// RN-Net run at a reduced size (see run_scaled.h).
#include "pipeline/rnnet/run_scaled.h"

#include <cmath>
#include <limits>
#include <string>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/error.h"

namespace rig::rnnet {

cv::Mat reduceDepth(const cv::Mat& depth, const cv::Size& size) {
  // Holes (0) must not pull the mean towards the camera: average only valid samples and keep a
  // hole where less than half of the footprint was valid.
  // NaN and inf are holes too (NaN fails > 0 but survives a product with 0; inf passes it).
  const cv::Mat valid = (depth > 0.f) & (depth < std::numeric_limits<float>::infinity());
  cv::Mat validF, sum, weight, clean = depth.clone();
  clean.setTo(0.f, ~valid);
  valid.convertTo(validF, CV_32F, 1.0 / 255.0);
  cv::resize(clean, sum, size, 0, 0, cv::INTER_AREA);
  cv::resize(validF, weight, size, 0, 0, cv::INTER_AREA);
  cv::Mat reduced;
  cv::divide(sum, weight, reduced);
  reduced.setTo(0.f, weight < 0.5f);  // also clears the 0 / 0 of empty footprints
  return reduced;
}

namespace {

// Interpolated unit vectors are shorter than 1; zero vectors ("no normal") stay zero.
cv::Mat resizeNormals(const cv::Mat& normal, const cv::Size& size, int interpolation) {
  cv::Mat resized;
  cv::resize(normal, resized, size, 0, 0, interpolation);
  for (int v = 0; v < resized.rows; ++v) {
    auto* row = resized.ptr<cv::Vec3f>(v);
    for (int u = 0; u < resized.cols; ++u) {
      const float length = static_cast<float>(cv::norm(row[u]));
      if (length > 1e-6f) row[u] /= length;
    }
  }
  return resized;
}

}  // namespace

cv::Mat enlargeNormals(const cv::Mat& normal, const cv::Size& size) {
  return resizeNormals(normal, size, cv::INTER_LINEAR);
}

int effectiveRunHeight(int height, int inputRows) {
  return height > 0 && height < inputRows ? height : 0;
}

Prediction runAtHeight(const Model& model, const cv::Mat& rgb, const cv::Mat& depth,
                       const RunOptions& options, int height) {
  if (effectiveRunHeight(height, rgb.rows) == 0) return model.run(rgb, depth, options);
  if (height % model.inputDivisor() != 0) {
    throw Error("rnnet: cannot run at height " + std::to_string(height) +
                ": it must be a multiple of " + std::to_string(model.inputDivisor()));
  }
  const cv::Size full = rgb.size();
  const cv::Size reduced(2 * height, height);
  cv::Mat smallRgb;
  cv::resize(rgb, smallRgb, reduced, 0, 0, cv::INTER_AREA);
  RunOptions smallOptions = options;
  if (!options.baseNormals.empty()) {
    smallOptions.baseNormals = resizeNormals(options.baseNormals, reduced, cv::INTER_AREA);
  }
  const Prediction small = model.run(smallRgb, reduceDepth(depth, reduced), smallOptions);
  Prediction result;
  cv::resize(small.reflectance, result.reflectance, full, 0, 0, cv::INTER_LINEAR);
  result.normal = enlargeNormals(small.normal, full);
  return result;
}

}  // namespace rig::rnnet
