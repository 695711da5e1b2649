// Synthetic sessions: the same pair repeated with realistic per-camera timestamps.
#include "drivers/fake/synthetic_session.h"

#include <cerrno>
#include <cmath>
#include <random>

#include "drivers/recording/recording.h"

namespace rig::drivers {

int writeSyntheticSession(const cv::Mat& topRgb, const cv::Mat& bottomRgb,
                          const SyntheticSessionOptions& options, const std::string& outDir,
                          std::string& error) {
  if (topRgb.empty() || bottomRgb.empty() || topRgb.size() != bottomRgb.size() ||
      topRgb.type() != CV_8UC3 || bottomRgb.type() != CV_8UC3) {
    error = "the top and bottom images must be 8-bit RGB of the same size";
    return -EINVAL;
  }
  if (options.frames < 1 || !(options.fps > 0) || options.jitterMs < 0 || options.latencyMs < 0) {
    error = "frames must be >= 1, fps > 0, jitter and latency >= 0";
    return -EINVAL;
  }
  RecordingWriter writer;
  if (int e = writer.create(outDir, error)) return e;

  std::mt19937_64 random(options.seed);
  const double periodNs = 1e9 / options.fps;
  const double offsetNs =
      options.bottomOffsetMs ? *options.bottomOffsetMs * 1e6
                             : std::uniform_real_distribution<double>(-0.5, 0.5)(random) * periodNs;
  std::normal_distribution<double> jitter(0.0, options.jitterMs * 1e6);

  const cv::Mat* images[2] = {&topRgb, &bottomRgb};
  const char* ids[2] = {"top", "bottom"};
  for (int c = 0; c < 2; ++c) {
    RecordedCamera camera;
    camera.id = ids[c];
    camera.identity = {"synthetic", std::string("synthetic ") + ids[c] + " camera",
                       std::string("SYNTH-") + (c == 0 ? "TOP" : "BOTTOM"),
                       std::string("synthetic-1.") + std::to_string(c + 1), ""};
    camera.mode = {options.encoding, topRgb.cols, topRgb.rows, options.fps};
    camera.controls.autoExposure = false;
    camera.controls.exposureTime100us = 100;
    camera.controls.gain = 0;
    camera.controls.autoWhiteBalance = false;
    camera.controls.whiteBalanceKelvin = 5000;
    writer.addCamera(camera);
  }
  // The two cameras' device clocks start at different times and tick at slightly different
  // rates; the host stamps each frame after a latency that varies from frame to frame.
  const double rate[2] = {1.0, 1.0 + options.driftPpm * 1e-6};
  const double start[2] = {0.0, offsetNs};
  for (int k = 0; k < options.frames; ++k) {
    for (int c = 0; c < 2; ++c) {
      Frame frame;
      frame.image = *images[c];
      frame.sequence = static_cast<uint64_t>(k);
      const double deviceNs = k * periodNs;
      frame.deviceTimestampNs =
          static_cast<int64_t>(std::llround(deviceNs)) + (c + 1) * 1000000000LL;
      const double latency = std::max(0.0, options.latencyMs * 1e6 + jitter(random));
      frame.monotonicNs =
          options.startNs +
          static_cast<int64_t>(std::llround(start[c] + deviceNs * rate[c] + latency));
      if (int e = writer.addFrame(ids[c], frame, error, options.encoding)) return e;
    }
    if (k == options.buttonPressAtFrame) {
      const int64_t at = options.startNs + static_cast<int64_t>(std::llround(k * periodNs));
      writer.addButtonEvent({ButtonEvent::Kind::Press, at});
      writer.addButtonEvent({ButtonEvent::Kind::Release, at + 150000000});
    }
  }
  return writer.finish("synthetic session", error);
}

}  // namespace rig::drivers
