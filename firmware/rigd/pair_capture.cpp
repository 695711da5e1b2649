// Pair selection with retries, exposure bracketing and the capture's metadata.
#include "firmware/rigd/pair_capture.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "drivers/camera_json.h"
#include "drivers/log.h"
#include "firmware/rigd/daemon_log.h"
#include "pipeline/core/error.h"

namespace rig::daemon {
namespace {

std::vector<FrameTimes> timesOf(const std::vector<drivers::Frame>& frames) {
  std::vector<FrameTimes> times;
  for (const auto& f : frames) times.push_back({f.monotonicNs, f.deviceTimestampNs});
  return times;
}

struct OnePair {
  drivers::Frame top, bottom;
  PairChoice choice;
  int attempts = 0;
  ClockMapping topClock, bottomClock;
};

std::string ms(int64_t ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", ns / 1e6);
  return text;
}

OnePair grabPair(CameraStream& top, CameraStream& bottom, int64_t notBeforeNs,
                 const PairSettings& settings, size_t skipFirst) {
  OnePair result;
  int64_t from = notBeforeNs;
  int64_t best = -1;
  for (int attempt = 0; attempt <= settings.retries; ++attempt) {
    result.attempts = attempt + 1;
    std::vector<drivers::Frame> topFrames, bottomFrames;
    std::string error;
    const size_t count = settings.framesPerAttempt + skipFirst;
    if (!top.waitFrames(from, count, settings.frameTimeoutMs, topFrames, error) ||
        !bottom.waitFrames(from, count, settings.frameTimeoutMs, bottomFrames, error)) {
      throw rig::Error("capture failed: " + error);
    }
    if (skipFirst > 0) {  // frames exposed while the controls changed
      topFrames.erase(topFrames.begin(), topFrames.begin() + std::min(skipFirst, topFrames.size()));
      bottomFrames.erase(bottomFrames.begin(),
                         bottomFrames.begin() + std::min(skipFirst, bottomFrames.size()));
    }
    result.topClock = ClockMapping::fit(top.history());
    result.bottomClock = ClockMapping::fit(bottom.history());
    result.choice = choosePair(timesOf(topFrames), result.topClock, timesOf(bottomFrames),
                               result.bottomClock, from, settings.maxSkewNs);
    if (result.choice.found) {
      result.top = topFrames[result.choice.top];
      result.bottom = bottomFrames[result.choice.bottom];
      if (attempt > 0) {
        logTo("capture", drivers::LogLevel::Info,
              "pair found on attempt " + std::to_string(attempt + 1) + " (skew " +
                  ms(result.choice.skewNs) + " ms)");
      }
      return result;
    }
    if (result.choice.bestSkewNs >= 0 && (best < 0 || result.choice.bestSkewNs < best)) {
      best = result.choice.bestSkewNs;
    }
    logTo("capture", drivers::LogLevel::Warning,
          "attempt " + std::to_string(attempt + 1) + ": best skew " +
              (result.choice.bestSkewNs < 0 ? std::string("n/a") : ms(result.choice.bestSkewNs)) +
              " ms above the bound " + ms(settings.maxSkewNs) + " ms, retrying");
    from = std::max(topFrames.back().monotonicNs, bottomFrames.back().monotonicNs) + 1;
  }
  throw rig::Error("no synchronized pair: the best top/bottom skew was " +
                   (best < 0 ? std::string("unknown") : ms(best)) + " ms, above the bound of " +
                   ms(settings.maxSkewNs) + " ms (capture.max_skew_ms), after " +
                   std::to_string(settings.retries + 1) + " attempts");
}

nlohmann::json frameJson(const CameraStream& stream, const drivers::Frame& frame,
                         const ClockMapping& clock) {
  nlohmann::json j = {{"identity", drivers::cameraIdentityJson(stream.identity())},
                      {"mode",
                       {{"encoding", drivers::encodingName(stream.mode().encoding)},
                        {"width", stream.mode().width},
                        {"height", stream.mode().height},
                        {"fps", stream.mode().fps}}},
                      {"sequence", frame.sequence},
                      {"monotonic_ns", frame.monotonicNs},
                      {"mapped_ns", clock.hostTime({frame.monotonicNs, frame.deviceTimestampNs})},
                      {"device_clock_used", clock.usesDeviceClock()},
                      {"arrival_jitter_ms", clock.residualNs() / 1e6},
                      {"controls", drivers::cameraControlsJson(stream.controls())}};
  if (frame.deviceTimestampNs) j["device_ns"] = *frame.deviceTimestampNs;
  return j;
}

// The pair the pipeline processes: its images, and its skew and frames in the metadata.
void keepAsReference(const OnePair& pair, const CameraStream& top, const CameraStream& bottom,
                     CapturedPair& captured) {
  captured.top = pair.top.image;
  captured.bottom = pair.bottom.image;
  nlohmann::json& meta = captured.metadata;
  meta["skew_ms"] = pair.choice.skewNs / 1e6;
  meta["host_skew_ms"] = pair.choice.hostSkewNs / 1e6;
  meta["attempts"] = pair.attempts;
  meta["top"] = frameJson(top, pair.top, pair.topClock);
  meta["bottom"] = frameJson(bottom, pair.bottom, pair.bottomClock);
}

}  // namespace

int64_t defaultMaxSkewNs(const drivers::CameraMode& mode) {
  const double fps = mode.fps > 0 ? mode.fps : 15;
  return static_cast<int64_t>(std::llround(0.5e9 / fps));
}

drivers::CameraControls lockedControls(const DaemonConfig& config,
                                       const drivers::CameraControls& topNow) {
  drivers::CameraControls locked;
  locked.autoExposure = false;
  locked.exposureTime100us = config.exposure100us ? config.exposure100us : topNow.exposureTime100us;
  locked.gain = config.gain ? config.gain : topNow.gain;
  locked.autoWhiteBalance = false;
  locked.whiteBalanceKelvin =
      config.whiteBalanceKelvin ? config.whiteBalanceKelvin : topNow.whiteBalanceKelvin;
  return locked;
}

namespace {

// Puts both cameras back on the locked exposure when bracketing ends, also when a step threw
// (an unplug, a skew failure, a timeout): otherwise they would stay at that step's exposure and
// the next capture would be centred there, drifting further at every failure.
class ExposureRestorer {
 public:
  ExposureRestorer(CameraStream& top, CameraStream& bottom, int exposure, int timeoutMs)
      : top_(top), bottom_(bottom), exposure_(exposure), timeoutMs_(timeoutMs) {}
  ExposureRestorer(const ExposureRestorer&) = delete;
  ExposureRestorer& operator=(const ExposureRestorer&) = delete;
  ~ExposureRestorer() {
    drivers::CameraControls restore;
    restore.autoExposure = false;
    restore.exposureTime100us = exposure_;
    for (CameraStream* stream : {&top_, &bottom_}) {  // each, also when the other fails
      int64_t ignored = 0;
      std::string error;
      try {
        if (!stream->applyControls(restore, timeoutMs_, ignored, error)) {
          logTo("capture", drivers::LogLevel::Warning,
                "bracketing: cannot restore the locked exposure: " + error);
        }
      } catch (const std::exception& e) {
        logTo("capture", drivers::LogLevel::Warning,
              std::string("bracketing: cannot restore the locked exposure: ") + e.what());
      }
    }
  }

 private:
  CameraStream& top_;
  CameraStream& bottom_;
  int exposure_;
  int timeoutMs_;
};

}  // namespace

CapturedPair capturePair(CameraStream& top, CameraStream& bottom, int64_t requestNs,
                         const PairSettings& settings) {
  CapturedPair captured;
  nlohmann::json& meta = captured.metadata;
  meta["request_ns"] = requestNs;
  meta["max_skew_ms"] = settings.maxSkewNs / 1e6;
  if (!settings.bracketing.enabled()) {
    keepAsReference(grabPair(top, bottom, requestNs, settings, 0), top, bottom, captured);
    meta["exposures"] = nlohmann::json::array();
    return captured;
  }
  // Bracketing: the same exposure on both cameras at each step, darkest first, then back.
  const drivers::CameraControls base = top.controls();
  const int centre = base.exposureTime100us.value_or(settings.baseExposure100us);
  const int n = settings.bracketing.exposures;
  const ExposureRestorer restorer(top, bottom, centre, settings.frameTimeoutMs);
  meta["exposures"] = nlohmann::json::array();
  double worstSkew = 0;
  for (int i = 0; i < n; ++i) {
    const double stops = settings.bracketing.stops * (i - (n - 1) / 2.0);
    const int exposure = std::max(1, static_cast<int>(std::lround(centre * std::pow(2.0, stops))));
    drivers::CameraControls step;
    step.autoExposure = false;
    step.exposureTime100us = exposure;
    int64_t topApplied = 0, bottomApplied = 0;
    std::string error;
    if (!top.applyControls(step, settings.frameTimeoutMs, topApplied, error, false) ||
        !bottom.applyControls(step, settings.frameTimeoutMs, bottomApplied, error, false)) {
      throw rig::Error("bracketing: " + error);
    }
    const int64_t from = std::max({requestNs, topApplied, bottomApplied});
    const OnePair pair = grabPair(top, bottom, from, settings, 1);
    captured.exposures.push_back({exposure, pair.top.image, pair.bottom.image});
    worstSkew = std::max(worstSkew, std::abs(pair.choice.skewNs / 1e6));
    meta["exposures"].push_back({{"exposure_time_100us", exposure},
                                 {"stops", stops},
                                 {"skew_ms", pair.choice.skewNs / 1e6},
                                 {"attempts", pair.attempts},
                                 {"top", frameJson(top, pair.top, pair.topClock)},
                                 {"bottom", frameJson(bottom, pair.bottom, pair.bottomClock)}});
    // The centre exposure (the locked one for odd N) is the reference.
    if (i == n / 2) keepAsReference(pair, top, bottom, captured);
  }
  meta["worst_skew_ms"] = worstSkew;
  return captured;
}

cv::Mat mergeBracket(const std::vector<cv::Mat>& rgb8, const std::vector<int>& exposure100us) {
  if (rgb8.size() < 2 || rgb8.size() != exposure100us.size()) {
    throw rig::Error("bracketing: need at least two exposures with their times");
  }
  std::vector<cv::Mat> bgr(rgb8.size());
  std::vector<float> seconds;
  for (size_t i = 0; i < rgb8.size(); ++i) {
    if (rgb8[i].type() != CV_8UC3 || rgb8[i].size() != rgb8[0].size()) {
      throw rig::Error("bracketing: exposure " + std::to_string(i) + " is not 8-bit RGB of " +
                       "the others' size");
    }
    cv::cvtColor(rgb8[i], bgr[i], cv::COLOR_RGB2BGR);
    seconds.push_back(static_cast<float>(exposure100us[i] * 1e-4));
  }
  // A camera that ignored the exposure control sent the same picture each time: Debevec's
  // fit then has nothing to recover and returns a black or meaningless map. The longest
  // exposure must be visibly brighter than the shortest (2 grey levels on the mean).
  const auto shortest = std::min_element(exposure100us.begin(), exposure100us.end());
  const auto longest = std::max_element(exposure100us.begin(), exposure100us.end());
  const double meanShort = cv::mean(rgb8[shortest - exposure100us.begin()])[1];
  const double meanLong = cv::mean(rgb8[longest - exposure100us.begin()])[1];
  if (*longest <= *shortest || meanLong < meanShort + 2.0) {
    throw rig::Error("bracketing: the exposures do not differ (green mean " +
                     std::to_string(meanShort) + " at " + std::to_string(*shortest) +
                     " x 100 us, " + std::to_string(meanLong) + " at " + std::to_string(*longest) +
                     "): the camera did not apply the exposure control");
  }
  cv::Mat response, hdr, rgb;
  cv::createCalibrateDebevec()->process(bgr, response, seconds);
  cv::createMergeDebevec()->process(bgr, hdr, seconds, response);
  cv::cvtColor(hdr, rgb, cv::COLOR_BGR2RGB);
  cv::patchNaNs(rgb, 0);
  double maxValue = 0;
  cv::minMaxLoc(rgb.reshape(1), nullptr, &maxValue);
  if (!(maxValue > 0) || !cv::checkRange(rgb)) {
    throw rig::Error("bracketing: the merged exposures give no usable radiance");
  }
  return rgb;
}

}  // namespace rig::daemon
