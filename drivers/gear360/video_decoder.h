// The interface of a compressed-video decoder (HEVC for the Gear 360), so the camera driver
// does not depend on libavcodec and tests can run without one.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace rig::drivers {

class VideoDecoder {
 public:
  virtual ~VideoDecoder() = default;
  // Decodes one access unit; appends every picture that came out (RGB CV_8UC3). Returns 0 or
  // -EBADMSG for data the decoder rejects (it goes on with the next unit).
  virtual int decode(const uint8_t* data, size_t size, std::vector<cv::Mat>& pictures) = 0;
};

}  // namespace rig::drivers
