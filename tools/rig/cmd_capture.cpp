// `rig capture`: grabs one synchronized top/bottom pair from live cameras or a recording.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "drivers/camera_json.h"
#include "drivers/fake/replay_camera.h"
#include "drivers/frame_pairing.h"
#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "pipeline/core/short_number.h"
#include "tools/cli/options.h"
#include "tools/rig/camera_session.h"
#include "tools/rig/command.h"

namespace {

constexpr const char* kSummary =
    "Grabs one synchronized pair: streams the top and bottom camera, pairs their frames by\n"
    "timestamp (mutual nearest, at most --max-skew-ms apart) and writes the first pair at or\n"
    "after --after-ms into DIR as top.png, bottom.png and capture.json (identities, timestamps,\n"
    "skew, controls). Sources: --replay REC (a recording) or --top CAM --bottom CAM (V4L2).";

int runCapture(int argc, char** argv) {
  rig::cli::Options options("capture", kSummary);
  options
      .required("out", "DIR",
                "folder for top.png, bottom.png, capture.json (written as DIR.partial, then moved "
                "into place)")
      .value("replay", "REC", "take the pair from this recording")
      .value("top", "CAM",
             "live top camera: /dev/videoN, v4l2:serial=S, v4l2:bus=B, gear360[:serial=S|:port=P]")
      .value("bottom", "CAM", "live bottom camera, same forms as --top")
      .value("frames", "N", "give up after this many frames per camera", "60")
      .value("after-ms", "MS", "skip pairs earlier than this after the first frame", "0")
      .value("max-skew-ms", "MS", "largest accepted top/bottom skew (default: half a frame)")
      .value("exposure", "N", "manual exposure for both cameras, in 100 us units")
      .value("gain", "G", "manual gain for both cameras")
      .value("white-balance", "K", "lock both cameras' white balance at K kelvin");
  if (!options.parse(argc, argv)) return 0;
  const bool live = options.has("top") || options.has("bottom");
  if (live == options.has("replay")) {
    throw rig::cli::UsageError("give either --replay REC or --top CAM --bottom CAM");
  }
  if (live && !(options.has("top") && options.has("bottom"))) {
    throw rig::cli::UsageError("live capture needs both --top and --bottom");
  }
  const long frames = options.integer("frames");
  if (frames < 1) throw rig::cli::UsageError("--frames must be at least 1");
  const double afterMs = options.number("after-ms");

  std::vector<std::unique_ptr<rig::drivers::Camera>> cameras;
  std::vector<rig::drivers::ReplayCamera*> replays;
  if (live) {
    cameras.push_back(rig::cli::makeLiveCamera(options.text("top")));
    cameras.push_back(rig::cli::makeLiveCamera(options.text("bottom")));
  } else {
    const auto recording = rig::cli::loadRecordingOrThrow(options.text("replay"));
    for (const char* role : {"top", "bottom"}) {
      if (!recording->camera(role)) {
        throw rig::Error(options.text("replay") + ": the recording has no " + role + " camera");
      }
      auto camera = std::make_unique<rig::drivers::ReplayCamera>(recording, role);
      replays.push_back(camera.get());
      cameras.push_back(std::move(camera));
    }
  }
  const std::vector<rig::drivers::CameraMode> modes = {
      rig::cli::startCamera(*cameras[0], "top"), rig::cli::startCamera(*cameras[1], "bottom")};
  // The same manual settings on both, so the pair matches photometrically.
  rig::drivers::CameraControls controls;
  if (options.has("exposure")) {
    controls.autoExposure = false;
    controls.exposureTime100us = static_cast<int>(options.integer("exposure"));
  }
  if (options.has("gain")) controls.gain = static_cast<int>(options.integer("gain"));
  if (options.has("white-balance")) {
    controls.autoWhiteBalance = false;
    controls.whiteBalanceKelvin = static_cast<int>(options.integer("white-balance"));
  }
  const char* roleNames[2] = {"top", "bottom"};
  for (int i = 0; i < 2; ++i) {
    if (int e = cameras[i]->setControls(controls)) {
      throw rig::Error(std::string(roleNames[i]) + " camera " + cameras[i]->identity().node +
                       ": cannot set exposure/gain/white balance: " + std::strerror(-e));
    }
  }
  double fps = modes[0].fps;
  if (!(fps > 0)) fps = 15;
  const double maxSkewMs = options.has("max-skew-ms") ? options.positive("max-skew-ms") : 500 / fps;

  rig::cli::StreamSettings settings;
  settings.maxFrames = static_cast<int>(frames);
  settings.idleStopNs = 3000000000;
  settings.modes = modes;
  if (!replays.empty()) settings.finished = [&](size_t i) { return replays[i]->finished(); };
  const auto logs =
      rig::cli::streamCameras({cameras[0].get(), cameras[1].get()}, {"top", "bottom"}, settings);
  for (const auto& log : logs) {
    if (!log.failure.empty()) throw rig::Error(log.role + " camera: " + log.failure);
    if (log.frames.empty()) throw rig::Error(log.role + " camera: delivered no frame");
  }
  std::vector<int64_t> topNs, bottomNs;
  for (const auto& f : logs[0].frames) topNs.push_back(f.monotonicNs);
  for (const auto& f : logs[1].frames) bottomNs.push_back(f.monotonicNs);
  const int64_t firstNs = std::min(topNs.front(), bottomNs.front());
  const auto pairs =
      rig::drivers::pairFrames(topNs, bottomNs, static_cast<int64_t>(maxSkewMs * 1e6));
  const rig::drivers::FramePair* chosen = nullptr;
  for (const auto& pair : pairs) {
    if (topNs[pair.top] - firstNs >= static_cast<int64_t>(afterMs * 1e6)) {
      chosen = &pair;
      break;
    }
  }
  if (!chosen) {
    throw rig::Error("no synchronized pair within " + rig::shortNumber(maxSkewMs) + " ms among " +
                     std::to_string(topNs.size()) + " top and " + std::to_string(bottomNs.size()) +
                     " bottom frames");
  }
  const auto& top = logs[0].frames[chosen->top];
  const auto& bottom = logs[1].frames[chosen->bottom];

  const std::string out = options.text("out");
  rig::writeFolderAtomically(out, [&](const std::string& partial) {
    rig::writePng(partial + "/top.png", top.image);
    rig::writePng(partial + "/bottom.png", bottom.image);
    nlohmann::json capture;
    capture["skew_ms"] = chosen->skewNs / 1e6;
    capture["max_skew_ms"] = maxSkewMs;
    const rig::drivers::Frame* frames2[2] = {&top, &bottom};
    const char* roles[2] = {"top", "bottom"};
    for (int i = 0; i < 2; ++i) {
      rig::drivers::CameraControls controls;
      cameras[i]->getControls(controls);
      nlohmann::json c = {{"identity", rig::drivers::cameraIdentityJson(cameras[i]->identity())},
                          {"sequence", frames2[i]->sequence},
                          {"monotonic_ns", frames2[i]->monotonicNs},
                          {"file", std::string(roles[i]) + ".png"}};
      if (frames2[i]->deviceTimestampNs) c["device_ns"] = *frames2[i]->deviceTimestampNs;
      if (controls.exposureTime100us) c["exposure_time_100us"] = *controls.exposureTime100us;
      if (controls.gain) c["gain"] = *controls.gain;
      capture[roles[i]] = c;
    }
    rig::writeAtomically(partial + "/capture.json", [&](const std::string& path) {
      std::ofstream file(path);
      file << capture.dump(1) << "\n";
      if (!file) throw rig::Error(path + ": cannot write");
    });
  });
  std::cout << "captured top #" << top.sequence << " and bottom #" << bottom.sequence << " (skew "
            << chosen->skewNs / 1e6 << " ms) to " << out << "\n";
  return 0;
}

}  // namespace

RIG_COMMAND("capture", "grab one synchronized top/bottom pair (live or from a recording)",
            runCapture);
