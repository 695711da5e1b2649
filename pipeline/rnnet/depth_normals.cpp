// The RN-Net input tensor: RGB + depth, and the depth normals for 7-channel graphs.
#include "pipeline/rnnet/depth_normals.h"

#include <cmath>

#include "pipeline/core/depth_normals.h"
#include "pipeline/core/error.h"
#include "pipeline/rnnet/model.h"

namespace rig::rnnet {

Tensor makeNetworkInput(const cv::Mat& rgb, const cv::Mat& depth, int channels,
                        const cv::Mat& baseNormals) {
  if (channels == 4) return makeInputTensor(rgb, depth);
  if (channels != 7)
    throw Error("rnnet: the model expects " + std::to_string(channels) +
                " input channels; supported are 4 (RGB, depth) and 7 (RGB, depth, depth normals)");
  const Tensor base = makeInputTensor(rgb, depth);
  if (!baseNormals.empty() &&
      (baseNormals.type() != CV_32FC3 || baseNormals.size() != rgb.size())) {
    throw Error("rnnet: base normals must be CV_32FC3 of the image's size");
  }
  // Read as one packed run below: a region of a larger image is copied first.
  const cv::Mat normals = baseNormals.empty()          ? normalsFromDepth(depth)
                          : baseNormals.isContinuous() ? baseNormals
                                                       : baseNormals.clone();
  Tensor t = Tensor::makeFloat(rgb.rows, rgb.cols, 7);
  const size_t pixels = static_cast<size_t>(rgb.rows) * rgb.cols;
  const auto* n = reinterpret_cast<const float*>(normals.data);
  for (size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 4; ++c) t.f[7 * i + c] = base.f[4 * i + c];
    for (int c = 0; c < 3; ++c) t.f[7 * i + 4 + c] = n[3 * i + c];
  }
  return t;
}

}  // namespace rig::rnnet
