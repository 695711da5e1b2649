// The camera reader thread: frames in, unplug/replug handling, control changes between frames.
#include "firmware/rigd/camera_stream.h"

#include <cerrno>
#include <chrono>
#include <cstring>

#include "drivers/log.h"
#include "firmware/rigd/daemon_log.h"

namespace rig::daemon {

int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

CameraStream::CameraStream(std::string role, drivers::Camera& camera, StreamSettings settings,
                           Callbacks callbacks)
    : role_(std::move(role)),
      camera_(camera),
      settings_(settings),
      callbacks_(std::move(callbacks)) {
  if (settings_.keepFrames < 2) settings_.keepFrames = 2;
}

CameraStream::~CameraStream() {
  stop();
}

int CameraStream::openAndStart(std::string& error) {
  const std::string name = role_ + " camera " + camera_.identity().node;
  if (int e = camera_.open()) {
    error = drivers::errorText(name + ": cannot open", e);
    return e;
  }
  const auto modes = camera_.modes();
  if (modes.empty()) {
    camera_.close();
    error = name + ": reports no capture mode";
    return -EINVAL;
  }
  drivers::CameraMode chosen = modes.front();
  if (settings_.width > 0) {
    bool found = false;
    for (const auto& mode : modes) {
      if (mode.width == settings_.width && mode.height == settings_.height) {
        chosen = mode;
        found = true;
        break;
      }
    }
    if (!found) {
      camera_.close();
      error = name + ": has no " + std::to_string(settings_.width) + "x" +
              std::to_string(settings_.height) + " mode (camera.mode)";
      return -EINVAL;
    }
  }
  if (int e = camera_.configure(chosen)) {
    camera_.close();
    error = drivers::errorText(name + ": cannot set its mode", e);
    return e;
  }
  if (int e = camera_.start()) {
    camera_.close();
    error = drivers::errorText(name + ": cannot start streaming", e);
    return e;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  mode_ = chosen;
  identity_ = camera_.identity();
  if (locked_.autoExposure || locked_.exposureTime100us || locked_.gain ||
      locked_.autoWhiteBalance || locked_.whiteBalanceKelvin) {
    if (int e = camera_.setControls(locked_)) {
      logTo("camera", drivers::LogLevel::Warning,
            drivers::errorText(name + ": cannot re-apply the locked controls", e));
    }
  }
  camera_.getControls(controls_);
  return 0;
}

int CameraStream::start(std::string& error) {
  const int result = openAndStart(error);
  streaming_ = result == 0;
  heartbeatNs_ = steadyNowNs();
  stopping_ = false;
  // Also when the camera is not there yet: the reader keeps trying and reports it back.
  thread_ = std::thread([this] { run(); });
  return result;
}

void CameraStream::stop() {
  stopping_ = true;
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (streaming_.exchange(false)) {
    camera_.stop();
    camera_.close();
  }
}

void CameraStream::lost(const std::string& why) {
  ++unplugs_;
  camera_.close();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    streaming_ = false;
    frames_.clear();
    history_.clear();
    if (applyRequests_ > applyDone_) {  // a waiting control change fails with the camera
      applyResult_ = -ENODEV;
      applyDone_ = applyRequests_;
      pending_.reset();
    }
  }
  changed_.notify_all();
  logTo("camera", drivers::LogLevel::Error, why);
  if (callbacks_.unplugged) callbacks_.unplugged(why);
}

void CameraStream::applyPending() {
  drivers::CameraControls controls;
  bool keep = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pending_) return;
    controls = *pending_;
    keep = pendingKeep_;
    pending_.reset();
  }
  const int result = camera_.setControls(controls);
  drivers::CameraControls readBack;
  camera_.getControls(readBack);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    applyResult_ = result;
    applyDone_ = applyRequests_;
    appliedNs_ = lastFrameNs_ + 1;
    controls_ = readBack;
    // Field by field: a later change of the exposure alone keeps the locked white balance.
    if (result == 0 && keep) drivers::applyControlChanges(locked_, controls);
  }
  changed_.notify_all();
}

void CameraStream::run() {
  const std::string name = role_ + " camera";
  while (!stopping_) {
    heartbeatNs_ = steadyNowNs();
    if (!streaming_) {
      std::string error;
      if (openAndStart(error) == 0) {
        streaming_ = true;
        logTo("camera", drivers::LogLevel::Info, name + ": back, streaming again");
        if (callbacks_.replugged) callbacks_.replugged();
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(settings_.reopenIntervalMs));
      }
      continue;
    }
    applyPending();
    drivers::Frame frame;
    const int status = camera_.nextFrame(frame, 50);
    drivers::CameraEvent event;
    while (camera_.pollEvent(event)) {
      if (event.kind == drivers::CameraEvent::Kind::FramesDropped) dropped_ += event.count;
    }
    if (status == 0) {
      ++framesSeen_;
      frame.encoded.clear();
      frame.encoded.shrink_to_fit();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        lastFrameNs_ = frame.monotonicNs;
        history_.push_back({frame.monotonicNs, frame.deviceTimestampNs});
        while (history_.size() > settings_.historyFrames) history_.pop_front();
        frames_.push_back(std::move(frame));
        while (frames_.size() > settings_.keepFrames) frames_.pop_front();
      }
      changed_.notify_all();
    } else if (status == -EBADMSG) {
      ++corrupt_;
    } else if (status == -EAGAIN) {
      continue;
    } else {
      lost(drivers::errorText(name + " " + camera_.identity().node + ": stream lost", status));
    }
  }
}

bool CameraStream::waitFrames(int64_t afterNs, size_t count, int timeoutMs,
                              std::vector<drivers::Frame>& out, std::string& error) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
  for (;;) {
    if (!streaming_) {
      error = role_ + " camera is unplugged";
      return false;
    }
    size_t after = 0;
    for (const auto& f : frames_) after += f.monotonicNs >= afterNs ? 1 : 0;
    if (after >= count || (after == frames_.size() && frames_.size() >= settings_.keepFrames)) {
      out.clear();
      for (const auto& f : frames_) {
        if (f.monotonicNs >= afterNs && out.size() < count) out.push_back(f);
      }
      return true;
    }
    if (stopping_) {
      error = role_ + " camera: rigd is stopping";
      return false;
    }
    if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) {
      error = role_ + " camera: no frame within " + std::to_string(timeoutMs) + " ms";
      return false;
    }
  }
}

bool CameraStream::applyControls(const drivers::CameraControls& controls, int timeoutMs,
                                 int64_t& appliedNs, std::string& error, bool keep) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!streaming_) {
    error = role_ + " camera is unplugged";
    return false;
  }
  pending_ = controls;
  pendingKeep_ = keep;
  const uint64_t ticket = ++applyRequests_;
  const bool done = changed_.wait_for(lock, std::chrono::milliseconds(timeoutMs),
                                      [&] { return applyDone_ >= ticket || stopping_.load(); });
  if (!done || applyDone_ < ticket) {
    pending_.reset();  // not taken by the reader yet: withdrawn; taken: it finishes either way
    error = role_ + " camera: controls not applied within " + std::to_string(timeoutMs) + " ms";
    return false;
  }
  if (applyResult_ != 0) {
    error =
        drivers::errorText(role_ + " camera: cannot set exposure/gain/white balance", applyResult_);
    return false;
  }
  appliedNs = appliedNs_;
  return true;
}

std::vector<FrameTimes> CameraStream::history() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {history_.begin(), history_.end()};
}

drivers::CameraIdentity CameraStream::identity() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return identity_;
}

drivers::CameraMode CameraStream::mode() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return mode_;
}

drivers::CameraControls CameraStream::controls() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return controls_;
}

}  // namespace rig::daemon
