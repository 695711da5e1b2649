// `rig replay`: plays a recording through the replay cameras, with injected faults, and
// reports what a consumer saw: frames, drops, corrupt frames, unplugs, pairing skew.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>

#include <nlohmann/json.hpp>

#include "drivers/fake/replay_camera.h"
#include "drivers/frame_pairing.h"
#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"
#include "tools/cli/options.h"
#include "tools/rig/camera_session.h"
#include "tools/rig/command.h"

namespace {

constexpr const char* kSummary =
    "Plays a recording through one replay camera per recorded camera, as a consumer would see\n"
    "it, and prints per camera the frames delivered, frames dropped (sequence gaps), corrupt\n"
    "frames, unplugs and recoveries, the frame interval, and the top/bottom pairing skew. Faults\n"
    "are injected by frame sequence number; --unplug-at applies to --fault-camera (default top).\n"
    "--realtime keeps the recorded timing; otherwise frames come as fast as possible.";

struct IntervalStats {
  double meanMs = 0, sdMs = 0;
};

IntervalStats intervals(const std::vector<rig::drivers::Frame>& frames) {
  IntervalStats stats;
  if (frames.size() < 2) return stats;
  std::vector<double> gaps;
  for (size_t i = 1; i < frames.size(); ++i) {
    // Only consecutive frames, so drops do not inflate the interval.
    if (frames[i].sequence != frames[i - 1].sequence + 1) continue;
    gaps.push_back((frames[i].monotonicNs - frames[i - 1].monotonicNs) / 1e6);
  }
  if (gaps.empty()) return stats;
  for (double g : gaps) stats.meanMs += g;
  stats.meanMs /= gaps.size();
  for (double g : gaps) stats.sdMs += (g - stats.meanMs) * (g - stats.meanMs);
  stats.sdMs = std::sqrt(stats.sdMs / gaps.size());
  return stats;
}

int runReplay(int argc, char** argv) {
  rig::cli::Options options("replay", kSummary);
  options.required("rec", "REC", "recording folder")
      .flag("realtime", "keep the recorded timing")
      .value("drop", "SEQS", "frames to drop, e.g. 3,4")
      .value("corrupt", "SEQS", "frames to deliver corrupted")
      .value("unplug-at", "SEQ", "unplug the fault camera when this frame is due")
      .value("replug-after-ms", "MS", "how long the camera stays unplugged", "300")
      .value("fault-camera", "ID", "which camera the faults apply to", "top")
      .value("max-skew-ms", "MS", "pairing limit (default: half a frame period)")
      .value("json", "FILE", "also write the report as JSON");
  if (!options.parse(argc, argv)) return 0;
  const auto recording = rig::cli::loadRecordingOrThrow(options.text("rec"));
  const std::string faultCamera = options.text("fault-camera");
  if (!recording->camera(faultCamera)) {
    throw rig::cli::UsageError("--fault-camera: the recording has no camera '" + faultCamera + "'");
  }
  rig::drivers::ReplayFaults faults;
  if (options.has("drop"))
    faults.dropSequences = rig::cli::parseSequenceList(options.text("drop"), "--drop");
  if (options.has("corrupt")) {
    faults.corruptSequences = rig::cli::parseSequenceList(options.text("corrupt"), "--corrupt");
  }
  if (options.has("unplug-at")) {
    const long at = options.integer("unplug-at");
    if (at < 0) throw rig::cli::UsageError("--unplug-at must be >= 0");
    faults.unplugAtSequence = static_cast<uint64_t>(at);
  }
  const double replugMs = options.number("replug-after-ms");
  if (replugMs < 0) throw rig::cli::UsageError("--replug-after-ms must be >= 0");
  faults.replugAfterNs = static_cast<int64_t>(replugMs * 1e6);
  const auto timing = options.flagSet("realtime") ? rig::drivers::ReplayTiming::Original
                                                  : rig::drivers::ReplayTiming::AsFastAsPossible;

  std::vector<std::unique_ptr<rig::drivers::ReplayCamera>> cameras;
  std::vector<rig::drivers::Camera*> pointers;
  std::vector<std::string> roles;
  for (const auto& recorded : recording->cameras) {
    cameras.push_back(std::make_unique<rig::drivers::ReplayCamera>(
        recording, recorded.id, timing,
        recorded.id == faultCamera ? faults : rig::drivers::ReplayFaults{}));
    rig::cli::startCamera(*cameras.back(), recorded.id);
    pointers.push_back(cameras.back().get());
    roles.push_back(recorded.id);
  }
  rig::cli::StreamSettings settings;
  settings.idleStopNs = 1000000000 + faults.replugAfterNs;
  settings.recoverNs = faults.replugAfterNs + 2000000000;
  settings.keepImages = false;
  settings.finished = [&](size_t i) { return cameras[i]->finished(); };
  const auto logs = rig::cli::streamCameras(pointers, roles, settings);

  nlohmann::json report;
  report["recording"] = recording->directory;
  std::cout << std::fixed << std::setprecision(2);
  for (const auto& log : logs) {
    const IntervalStats stats = intervals(log.frames);
    std::cout << "camera " << log.role << ": " << log.frames.size() << " frames, " << log.dropped
              << " dropped, " << log.corrupt << " corrupt, " << log.unplugs << " unplugged, "
              << log.recoveries << " recovered; interval " << stats.meanMs << " ms (sd "
              << stats.sdMs << ")";
    if (!log.failure.empty()) std::cout << "; stopped: " << log.failure;
    std::cout << "\n";
    report["cameras"][log.role] = {{"frames", log.frames.size()},  {"dropped", log.dropped},
                                   {"corrupt", log.corrupt},       {"unplugs", log.unplugs},
                                   {"recoveries", log.recoveries}, {"interval_ms", stats.meanMs},
                                   {"interval_sd_ms", stats.sdMs}, {"failure", log.failure}};
  }
  const auto* top = recording->camera("top");
  if (top && recording->camera("bottom") && logs.size() >= 2) {
    const double fps = top->mode.fps > 0 ? top->mode.fps : 15;
    const double maxSkewMs =
        options.has("max-skew-ms") ? options.positive("max-skew-ms") : 500 / fps;
    std::vector<int64_t> topNs, bottomNs;
    for (const auto& log : logs) {
      auto& target = log.role == "top" ? topNs : bottomNs;
      if (log.role != "top" && log.role != "bottom") continue;
      for (const auto& frame : log.frames) target.push_back(frame.monotonicNs);
    }
    const auto pairs =
        rig::drivers::pairFrames(topNs, bottomNs, static_cast<int64_t>(maxSkewMs * 1e6));
    double meanAbs = 0, maxAbs = 0;
    for (const auto& pair : pairs) {
      meanAbs += std::abs(pair.skewNs) / 1e6;
      maxAbs = std::max(maxAbs, std::abs(pair.skewNs) / 1e6);
    }
    if (!pairs.empty()) meanAbs /= pairs.size();
    std::cout << "pairs: " << pairs.size() << " within " << maxSkewMs << " ms; |skew| mean "
              << meanAbs << " ms, max " << maxAbs << " ms\n";
    report["pairs"] = {{"count", pairs.size()},
                       {"max_skew_limit_ms", maxSkewMs},
                       {"abs_skew_mean_ms", meanAbs},
                       {"abs_skew_max_ms", maxAbs}};
  }
  report["button_events"] = nlohmann::json::array();
  for (const auto& event : recording->buttonEvents) {
    const double at = (event.timestampNs - recording->startNs()) / 1e9;
    std::cout << "button: " << rig::drivers::buttonEventName(event.kind) << " at +" << at << " s\n";
    report["button_events"].push_back(
        {{"kind", rig::drivers::buttonEventName(event.kind)}, {"seconds", at}});
  }
  if (options.has("json")) {
    rig::writeAtomically(options.text("json"), [&](const std::string& path) {
      std::ofstream out(path);
      out << report.dump(1) << "\n";
      if (!out) throw rig::Error(path + ": cannot write");
    });
  }
  bool failed = false;
  for (const auto& log : logs) failed |= !log.failure.empty();
  return failed ? 1 : 0;
}

}  // namespace

RIG_COMMAND("replay", "play a recording with injected faults and report what came out", runReplay);
