// One camera streaming on its own reader thread: keeps its latest frames for captures, the
// timestamp history for clock mapping, applies control changes between frames, and reopens the
// camera after an unplug, reporting both to the event loop.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drivers/camera.h"
#include "drivers/clock.h"
#include "firmware/rigd/frame_sync.h"

namespace rig::daemon {

struct StreamSettings {
  int width = 0;  // wanted mode; 0 = the camera's first mode
  int height = 0;
  size_t keepFrames = 6;      // latest frames kept with their images
  size_t historyFrames = 64;  // latest timestamps kept for the clock mapping
  int reopenIntervalMs = 100;
};

class CameraStream {
 public:
  // Called on the reader thread; the daemon posts them to its loop.
  struct Callbacks {
    std::function<void(const std::string& why)> unplugged;
    std::function<void()> replugged;
  };

  CameraStream(std::string role, drivers::Camera& camera, StreamSettings settings,
               Callbacks callbacks);
  ~CameraStream();
  CameraStream(const CameraStream&) = delete;
  CameraStream& operator=(const CameraStream&) = delete;

  // Opens, configures and starts the camera on the calling thread, then starts the reader.
  // Returns 0, or -errno with `error` naming the camera and the step that failed; the reader
  // then keeps reopening it and calls `replugged` once it streams.
  int start(std::string& error);
  // Stops the reader and closes the camera.
  void stop();

  // Waits (at most timeoutMs of real time) until `count` frames captured at or after afterNs
  // are kept, and copies them (images shared, not copied). False with `error` on timeout or
  // when the camera goes away meanwhile.
  bool waitFrames(int64_t afterNs, size_t count, int timeoutMs, std::vector<drivers::Frame>& out,
                  std::string& error);
  // Applies `controls` between two frames; returns once done (false with `error` when the
  // camera refused them or timeoutMs passed) and sets appliedNs to the frame clock's time then.
  // With `keep` the fields set join the locked controls re-applied after a replug; a bracketing
  // step passes false, so a step that fails midway is not what the camera comes back with.
  // On a timeout the request is withdrawn (not applied later behind the caller's back).
  bool applyControls(const drivers::CameraControls& controls, int timeoutMs, int64_t& appliedNs,
                     std::string& error, bool keep = true);

  std::vector<FrameTimes> history() const;
  bool streaming() const { return streaming_.load(); }
  // Real (steady) time of the reader's last turn, for the watchdog.
  int64_t heartbeatNs() const { return heartbeatNs_.load(); }
  const std::string& role() const { return role_; }
  drivers::CameraIdentity identity() const;
  drivers::CameraMode mode() const;
  drivers::CameraControls controls() const;  // as last read back from the camera
  uint64_t framesSeen() const { return framesSeen_.load(); }
  uint64_t corruptFrames() const { return corrupt_.load(); }
  uint64_t droppedFrames() const { return dropped_.load(); }
  uint64_t unplugs() const { return unplugs_.load(); }

 private:
  int openAndStart(std::string& error);
  void run();
  void lost(const std::string& why);
  void applyPending();

  std::string role_;
  drivers::Camera& camera_;
  StreamSettings settings_;
  Callbacks callbacks_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<drivers::Frame> frames_;
  std::deque<FrameTimes> history_;
  drivers::CameraIdentity identity_;
  drivers::CameraMode mode_;
  drivers::CameraControls controls_;  // read back
  drivers::CameraControls locked_;    // re-applied after a replug
  std::optional<drivers::CameraControls> pending_;
  bool pendingKeep_ = true;
  uint64_t applyRequests_ = 0;
  uint64_t applyDone_ = 0;
  int applyResult_ = 0;
  int64_t appliedNs_ = 0;
  int64_t lastFrameNs_ = 0;

  std::atomic<bool> streaming_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<int64_t> heartbeatNs_{0};
  std::atomic<uint64_t> framesSeen_{0}, corrupt_{0}, dropped_{0}, unplugs_{0};
  std::thread thread_;
};

// Real (steady) nanoseconds, for timeouts and heartbeats.
int64_t steadyNowNs();

}  // namespace rig::daemon
