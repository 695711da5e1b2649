// Resampling an equirect image by a 3D rotation of the scene.
#include "pipeline/core/rotate.h"

#include "pipeline/core/equirect.h"

namespace rig {

cv::Mat padForRemap(const cv::Mat& image) {
  const int w = image.cols;
  const int h = image.rows;
  const int p = kRemapPad;
  cv::Mat padded(h + 2 * p, w + 2 * p, image.type());
  // Body with wrapped columns.
  cv::Mat body = padded.rowRange(p, p + h);
  image.copyTo(body.colRange(p, p + w));
  image.colRange(w - p, w).copyTo(body.colRange(0, p));
  image.colRange(0, p).copyTo(body.colRange(p + w, p + w + p));
  // Beyond a pole, row -1-k at longitude lon is row k at lon + 180 degrees.
  for (int k = 0; k < p; ++k) {
    cv::Mat topSrc = padded.row(p + k);
    cv::Mat botSrc = padded.row(p + h - 1 - k);
    cv::Mat topDst = padded.row(p - 1 - k);
    cv::Mat botDst = padded.row(p + h + k);
    for (int u = 0; u < w + 2 * p; ++u) {
      const int uu = p + (((u - p) + w / 2) % w + w) % w;
      topSrc.col(uu).copyTo(topDst.col(u));
      botSrc.col(uu).copyTo(botDst.col(u));
    }
  }
  return padded;
}

void rotationMaps(int width, int height, const Eigen::Matrix3d& rotation, cv::Mat& mapU,
                  cv::Mat& mapV) {
  const Equirect grid(width, height);
  mapU.create(height, width, CV_32F);
  mapV.create(height, width, CV_32F);
  const Eigen::Matrix3d inverse = rotation.transpose();
  for (int v = 0; v < height; ++v) {
    float* mu = mapU.ptr<float>(v);
    float* mv = mapV.ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector2d src = grid.pixel(inverse * grid.direction(u, v));
      mu[u] = static_cast<float>(src.x() + kRemapPad);
      mv[u] = static_cast<float>(src.y() + kRemapPad);
    }
  }
}

cv::Mat rotateEquirect(const cv::Mat& image, const Eigen::Matrix3d& rotation, int interpolation) {
  cv::Mat mapU, mapV;
  rotationMaps(image.cols, image.rows, rotation, mapU, mapV);
  cv::Mat out;
  cv::remap(padForRemap(image), out, mapU, mapV, interpolation, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace rig
