// `rig record`: writes a recording (drivers/RECORDING.md) from a synthetic room or live cameras.
#include <cmath>
#include <iostream>

#include "drivers/fake/synthetic_session.h"
#include "drivers/recording/recording.h"
#include "pipeline/core/error.h"
#include "pipeline/core/image_io.h"
#include "tools/cli/options.h"
#include "tools/rig/camera_session.h"
#include "tools/rig/command.h"

namespace {

constexpr const char* kSummary =
    "Records a capture session to a folder: index.json plus one PNG or JPEG per frame (format in\n"
    "drivers/RECORDING.md). With --room DIR it takes DIR/top.png and DIR/bottom.png (a rig synth\n"
    "room) and makes a short session of two free-running cameras: the bottom one starts up to\n"
    "half a frame from the top one, its clock drifts by --drift-ppm, and every host timestamp\n"
    "has latency jitter. With --top CAM --bottom CAM it records live V4L2 cameras instead.";

void recordRoom(const rig::cli::Options& options, const std::string& out) {
  const std::string room = options.text("room");
  const cv::Mat top = rig::readPng(room + "/top.png");
  const cv::Mat bottom = rig::readPng(room + "/bottom.png");
  if (top.size() != bottom.size()) {
    throw rig::Error(room + ": top.png and bottom.png differ in size");
  }
  rig::drivers::SyntheticSessionOptions session;
  session.frames = static_cast<int>(options.integer("frames"));
  if (session.frames < 1) throw rig::cli::UsageError("--frames must be at least 1");
  session.fps = options.positive("fps");
  session.seed = static_cast<uint64_t>(options.integer("seed"));
  session.jitterMs = options.number("jitter-ms");
  session.driftPpm = options.number("drift-ppm");
  if (session.jitterMs < 0) throw rig::cli::UsageError("--jitter-ms must be >= 0");
  if (options.has("offset-ms")) session.bottomOffsetMs = options.number("offset-ms");
  session.encoding = options.flagSet("jpeg") ? rig::drivers::FrameEncoding::Jpeg
                                             : rig::drivers::FrameEncoding::Png;
  session.buttonPressAtFrame = options.has("button-at")
                                   ? static_cast<int>(options.integer("button-at"))
                                   : session.frames / 2;
  std::string error;
  if (rig::drivers::writeSyntheticSession(top, bottom, session, out, error) != 0) {
    throw rig::Error(error);
  }
  std::cout << "recorded " << session.frames << " frames per camera from " << room << " to " << out
            << "\n";
}

void recordLive(const rig::cli::Options& options, const std::string& out) {
  const int frames = static_cast<int>(options.integer("frames"));
  if (frames < 1) throw rig::cli::UsageError("--frames must be at least 1");
  auto top = rig::cli::makeLiveCamera(options.text("top"));
  auto bottom = rig::cli::makeLiveCamera(options.text("bottom"));
  const std::vector<rig::drivers::CameraMode> modes = {rig::cli::startCamera(*top, "top"),
                                                       rig::cli::startCamera(*bottom, "bottom")};
  rig::drivers::RecordingWriter writer;
  std::string error;
  if (writer.create(out, error) != 0) throw rig::Error(error);
  const std::vector<rig::drivers::Camera*> cameras = {top.get(), bottom.get()};
  const std::vector<std::string> roles = {"top", "bottom"};
  for (size_t i = 0; i < cameras.size(); ++i) {
    rig::drivers::RecordedCamera recorded;
    recorded.id = roles[i];
    recorded.identity = cameras[i]->identity();
    recorded.mode = modes[i];
    cameras[i]->getControls(recorded.controls);
    writer.addCamera(recorded);
  }
  rig::cli::StreamSettings settings;
  settings.maxFrames = frames;
  settings.idleStopNs = 2000000000;
  settings.modes = modes;
  const auto logs = rig::cli::streamCameras(cameras, roles, settings);
  for (const auto& log : logs) {
    if (!log.failure.empty()) throw rig::Error(log.role + " camera: " + log.failure);
    for (const auto& frame : log.frames) {
      if (writer.addFrame(log.role, frame, error) != 0) throw rig::Error(error);
    }
  }
  if (writer.finish("rig record (live)", error) != 0) throw rig::Error(error);
  std::cout << "recorded " << logs[0].frames.size() << " top and " << logs[1].frames.size()
            << " bottom frames to " << out << "\n";
}

int runRecord(int argc, char** argv) {
  rig::cli::Options options("record", kSummary);
  options.required("out", "REC", "recording folder to create")
      .value("room", "DIR", "rig synth room folder holding top.png and bottom.png")
      .value("top", "CAM",
             "live top camera: /dev/videoN, v4l2:serial=S, v4l2:bus=B, gear360[:serial=S|:port=P]")
      .value("bottom", "CAM", "live bottom camera, same forms as --top")
      .value("frames", "N", "frames per camera", "8")
      .value("fps", "F", "frame rate of the synthetic cameras", "15")
      .value("seed", "S", "seed of the synthetic timing", "1")
      .value("jitter-ms", "MS", "standard deviation of the host timestamp jitter", "0.4")
      .value("drift-ppm", "PPM", "bottom camera clock rate error", "60")
      .value("offset-ms", "MS", "bottom camera start offset (default: drawn in +-half a frame)")
      .value("button-at", "K", "record a button press at frame K (default: the middle one)")
      .flag("jpeg", "store synthetic frames as JPEG instead of PNG");
  if (!options.parse(argc, argv)) return 0;
  const bool live = options.has("top") || options.has("bottom");
  if (live == options.has("room")) {
    throw rig::cli::UsageError("give either --room DIR or --top CAM --bottom CAM");
  }
  if (live && !(options.has("top") && options.has("bottom"))) {
    throw rig::cli::UsageError("live recording needs both --top and --bottom");
  }
  if (live) {
    recordLive(options, options.text("out"));
  } else {
    recordRoom(options, options.text("out"));
  }
  return 0;
}

}  // namespace

RIG_COMMAND("record", "record a capture session (from a synth room or live cameras)", runRecord);
