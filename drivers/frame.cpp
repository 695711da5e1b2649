// Names of frame encodings, as written in recordings.
#include "drivers/frame.h"

namespace rig::drivers {
namespace {
struct EncodingName {
  FrameEncoding encoding;
  const char* name;
};
constexpr EncodingName kNames[] = {
    {FrameEncoding::None, "none"},   {FrameEncoding::Png, "png"},   {FrameEncoding::Jpeg, "jpeg"},
    {FrameEncoding::Mjpeg, "mjpeg"}, {FrameEncoding::Yuyv, "yuyv"}, {FrameEncoding::Hevc, "hevc"},
};
}  // namespace

const char* encodingName(FrameEncoding encoding) {
  for (const auto& entry : kNames) {
    if (entry.encoding == encoding) return entry.name;
  }
  return "none";
}

FrameEncoding encodingFromName(const std::string& name) {
  for (const auto& entry : kNames) {
    if (name == entry.name) return entry.encoding;
  }
  return FrameEncoding::None;
}

}  // namespace rig::drivers
