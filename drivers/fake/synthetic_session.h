// Makes a short recording from one synthetic stereo pair (a `rig synth` room), with the
// timestamp behaviour of two free-running USB cameras: an offset, clock drift, jitter.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "drivers/frame.h"

namespace rig::drivers {

struct SyntheticSessionOptions {
  int frames = 8;
  double fps = 15;
  uint64_t seed = 1;
  // Delivery latency jitter per frame (USB and scheduling), standard deviation.
  double jitterMs = 0.4;
  // Mean latency from exposure to the host timestamp.
  double latencyMs = 12;
  // The bottom camera's start relative to the top one; unset = drawn in +-half a period.
  std::optional<double> bottomOffsetMs;
  // The bottom camera's clock rate error relative to the top one.
  double driftPpm = 60;
  FrameEncoding encoding = FrameEncoding::Png;
  // Adds a button press (and release 150 ms later) at this top frame's time; -1 for none.
  int buttonPressAtFrame = -1;
  // CLOCK_MONOTONIC of the first top frame.
  int64_t startNs = 5000000000;
};

// Writes the recording to outDir. Images are RGB CV_8UC3 of one size. Returns 0 or -errno with
// `error` set.
int writeSyntheticSession(const cv::Mat& topRgb, const cv::Mat& bottomRgb,
                          const SyntheticSessionOptions& options, const std::string& outDir,
                          std::string& error);

}  // namespace rig::drivers
