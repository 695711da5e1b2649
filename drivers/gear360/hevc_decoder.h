// HEVC decoding of the Gear 360 video with libavcodec: the V4L2 memory-to-memory hardware
// decoder when the box has one, the software decoder otherwise.
#pragma once

#include <memory>
#include <string>

#include "drivers/gear360/video_decoder.h"

namespace rig::drivers {

// nullptr and error = -errno when no HEVC decoder can be opened. `chosen` names the decoder
// used ("hevc_v4l2m2m" or "hevc").
std::unique_ptr<VideoDecoder> makeHevcDecoder(int& error, std::string* chosen = nullptr);

}  // namespace rig::drivers
