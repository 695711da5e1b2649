// Streaming from several cameras at once, with unplug recovery, for the capture commands.
#include "tools/rig/camera_session.h"

#include <cerrno>
#include <cstring>
#include <sstream>
#include <thread>

#include "drivers/camera_selector.h"
#include "drivers/clock.h"
#include "drivers/live_camera.h"
#include "pipeline/core/error.h"
#include "tools/cli/options.h"

namespace rig::cli {

std::shared_ptr<drivers::Recording> loadRecordingOrThrow(const std::string& directory) {
  auto recording = std::make_shared<drivers::Recording>();
  std::string error;
  if (drivers::loadRecording(directory, *recording, error) != 0) throw rig::Error(error);
  return recording;
}

std::unique_ptr<drivers::Camera> makeLiveCamera(const std::string& spec) {
  drivers::CameraSelector selector;
  std::string error;
  if (!drivers::parseCameraSelector(spec, selector, error)) throw UsageError(error);
  auto camera = drivers::makeLiveCamera(selector, error);
  if (!camera) throw rig::Error("camera '" + spec + "': " + error);
  return camera;
}

drivers::CameraMode startCamera(drivers::Camera& camera, const std::string& role, int width,
                                int height) {
  const std::string name = role + " camera " + camera.identity().node;
  if (int e = camera.open()) throw rig::Error(name + ": cannot open: " + std::strerror(-e));
  const auto modes = camera.modes();
  if (modes.empty()) throw rig::Error(name + ": reports no capture mode");
  drivers::CameraMode chosen = modes.front();
  if (width > 0) {
    bool found = false;
    for (const auto& mode : modes) {
      if (mode.width == width && mode.height == height) {
        chosen = mode;
        found = true;
        break;
      }
    }
    if (!found) {
      throw rig::Error(name + ": has no " + std::to_string(width) + "x" + std::to_string(height) +
                       " mode");
    }
  }
  if (int e = camera.configure(chosen)) {
    throw rig::Error(name + ": cannot set its mode: " + std::strerror(-e));
  }
  if (int e = camera.start()) throw rig::Error(name + ": cannot start: " + std::strerror(-e));
  return chosen;
}

namespace {

void streamOne(size_t index, drivers::Camera& camera, const StreamSettings& settings,
               StreamLog& log) {
  const int64_t begin = drivers::monotonicNowNs();
  int64_t lastFrameAt = begin;
  auto drainEvents = [&] {
    drivers::CameraEvent event;
    while (camera.pollEvent(event)) {
      if (event.kind == drivers::CameraEvent::Kind::FramesDropped) log.dropped += event.count;
      log.events.push_back(event);
    }
  };
  for (;;) {
    const int64_t now = drivers::monotonicNowNs();
    if (settings.maxFrames > 0 && static_cast<int>(log.frames.size()) >= settings.maxFrames) break;
    if (settings.durationNs > 0 && now - begin >= settings.durationNs) break;
    if (settings.idleStopNs > 0 && now - lastFrameAt >= settings.idleStopNs) break;
    if (settings.finished && settings.finished(index)) break;
    drivers::Frame frame;
    const int status = camera.nextFrame(frame, 50);
    drainEvents();
    if (status == 0) {
      lastFrameAt = drivers::monotonicNowNs();
      if (!settings.keepImages) frame.image.release();
      frame.encoded.clear();
      log.frames.push_back(std::move(frame));
    } else if (status == -EBADMSG) {
      ++log.corrupt;
    } else if (status == -EAGAIN) {
      continue;
    } else if (status == -ENODEV || status == -EIO) {
      ++log.unplugs;
      camera.close();
      const int64_t giveUp = drivers::monotonicNowNs() + settings.recoverNs;
      bool back = false;
      while (drivers::monotonicNowNs() < giveUp) {
        if (camera.open() == 0) {
          const auto modes = camera.modes();
          const drivers::CameraMode mode =
              index < settings.modes.size()
                  ? settings.modes[index]
                  : (modes.empty() ? drivers::CameraMode{} : modes.front());
          if (camera.configure(mode) == 0 && camera.start() == 0) {
            back = true;
            break;
          }
          camera.close();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      drainEvents();
      if (!back) {
        log.failure =
            "unplugged and not back within " + std::to_string(settings.recoverNs / 1000000) + " ms";
        break;
      }
      ++log.recoveries;
      lastFrameAt = drivers::monotonicNowNs();
    } else {
      log.failure = std::string("stream failed: ") + std::strerror(-status);
      break;
    }
  }
  camera.stop();
}

}  // namespace

std::vector<StreamLog> streamCameras(const std::vector<drivers::Camera*>& cameras,
                                     const std::vector<std::string>& roles,
                                     const StreamSettings& settings) {
  std::vector<StreamLog> logs(cameras.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < cameras.size(); ++i) {
    logs[i].role = roles[i];
    threads.emplace_back([&, i] { streamOne(i, *cameras[i], settings, logs[i]); });
  }
  for (auto& thread : threads) thread.join();
  return logs;
}

std::set<uint64_t> parseSequenceList(const std::string& text, const std::string& option) {
  std::set<uint64_t> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    char* end = nullptr;
    errno = 0;
    const unsigned long long value = std::strtoull(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || errno != 0 || item[0] == '-') {
      throw UsageError(option + ": '" + item + "' is not a frame number");
    }
    values.insert(value);
  }
  return values;
}

}  // namespace rig::cli
