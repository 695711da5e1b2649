// The unit every camera driver delivers: one image with its timestamps and sequence number.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace rig::drivers {

// How Frame::encoded is to be read. Drivers decode what they can into Frame::image; a driver
// that cannot (HEVC without a decoder) leaves the image empty and hands the bytes on.
enum class FrameEncoding { None, Png, Jpeg, Mjpeg, Yuyv, Hevc };

const char* encodingName(FrameEncoding encoding);
// Returns FrameEncoding::None for an unknown name.
FrameEncoding encodingFromName(const std::string& name);

struct Frame {
  // Decoded 8-bit RGB (CV_8UC3, RGB order as everywhere in this project); may be empty.
  cv::Mat image;
  // The bytes as the device sent them (MJPEG, YUYV, HEVC) or as a recording stored them.
  std::vector<uint8_t> encoded;
  FrameEncoding encoding = FrameEncoding::None;
  // CLOCK_MONOTONIC nanoseconds at which the frame was captured (the kernel buffer timestamp
  // when the device gives a monotonic one, else the time the driver received it).
  int64_t monotonicNs = 0;
  // The camera's own clock, in nanoseconds, when its stream carries one.
  std::optional<int64_t> deviceTimestampNs;
  // Counts frames the device produced; a gap means frames were dropped.
  uint64_t sequence = 0;
};

}  // namespace rig::drivers
