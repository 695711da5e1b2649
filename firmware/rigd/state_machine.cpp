// rigd's state machine: the transitions, and the LED pattern of each state.
#include "firmware/rigd/state_machine.h"

namespace rig::daemon {

const char* stateName(State state) {
  switch (state) {
    case State::Starting:
      return "starting";
    case State::Idle:
      return "idle";
    case State::Capturing:
      return "capturing";
    case State::Processing:
      return "processing";
    case State::Calibrating:
      return "calibrating";
    case State::Error:
      return "error";
  }
  return "?";
}

const char* faultName(Fault fault) {
  switch (fault) {
    case Fault::None:
      return "none";
    case Fault::CameraMissing:
      return "camera-missing";
    case Fault::StorageFull:
      return "storage-full";
    case Fault::StartupFailed:
      return "startup-failed";
    case Fault::CaptureFailed:
      return "capture-failed";
    case Fault::JobFailed:
      return "job-failed";
    case Fault::CalibrationFailed:
      return "calibration-failed";
  }
  return "?";
}

const char* eventName(Event::Kind kind) {
  using K = Event::Kind;
  switch (kind) {
    case K::StartupDone:
      return "startup-done";
    case K::StartupFailed:
      return "startup-failed";
    case K::Click:
      return "click";
    case K::LongPress:
      return "long-press";
    case K::CaptureRequest:
      return "capture-request";
    case K::CalibrateRequest:
      return "calibrate-request";
    case K::CalibrateFinish:
      return "calibrate-finish";
    case K::CaptureDone:
      return "capture-done";
    case K::CaptureFailed:
      return "capture-failed";
    case K::JobDone:
      return "job-done";
    case K::JobFailed:
      return "job-failed";
    case K::JobsResumed:
      return "jobs-resumed";
    case K::CameraUnplugged:
      return "camera-unplugged";
    case K::CameraReplugged:
      return "camera-replugged";
    case K::StorageFull:
      return "storage-full";
    case K::StorageOk:
      return "storage-ok";
    case K::CalibrationShotDone:
      return "calibration-shot-done";
    case K::CalibrationShotFailed:
      return "calibration-shot-failed";
    case K::CalibrationDone:
      return "calibration-done";
    case K::CalibrationFailed:
      return "calibration-failed";
  }
  return "?";
}

StateMachine::StateMachine(int queueLimit) : queueLimit_(queueLimit < 1 ? 1 : queueLimit) {}

State StateMachine::state() const {
  if (fault_ != Fault::None) return State::Error;
  if (!started_) return State::Starting;
  if (calibrating_) return State::Calibrating;
  if (capturing_) return State::Capturing;
  if (pendingJobs_ > 0) return State::Processing;
  return State::Idle;
}

bool StateMachine::blockingFault() const {
  return fault_ == Fault::CameraMissing || fault_ == Fault::StartupFailed;
}

void StateMachine::setFault(Fault fault, const std::string& detail) {
  fault_ = fault;
  faultDetail_ = detail;
}

std::vector<Action> StateMachine::requestCapture(const std::string& source) {
  if (!started_) return {{Action::Kind::Refuse, "rigd is still starting"}};
  if (blockingFault()) return {{Action::Kind::Refuse, faultDetail_}};
  const int waiting = pendingJobs_ + queuedRequests_ + (capturing_ ? 1 : 0);
  if (waiting >= queueLimit_) {
    return {{Action::Kind::Refuse, "queue full: " + std::to_string(waiting) +
                                       " captures wait for processing (queue.limit " +
                                       std::to_string(queueLimit_) + "), " + source +
                                       " request refused"}};
  }
  // A new request retries what failed before; a full disk is checked again by the capture.
  if (fault_ != Fault::None) setFault(Fault::None, "");
  if (capturing_) {
    ++queuedRequests_;
    return {};
  }
  capturing_ = true;
  return {{Action::Kind::StartCapture, source}};
}

std::vector<Action> StateMachine::startQueued() {
  if (queuedRequests_ == 0 || capturing_) return {};
  --queuedRequests_;
  capturing_ = true;
  return {{Action::Kind::StartCapture, "queued request"}};
}

std::vector<Action> StateMachine::handle(const Event& event) {
  using K = Event::Kind;
  switch (event.kind) {
    case K::StartupDone:
      started_ = true;
      if (fault_ == Fault::StartupFailed) setFault(Fault::None, "");
      return {};
    case K::StartupFailed:
      setFault(Fault::StartupFailed, event.detail);
      return {};
    case K::Click:
    case K::CaptureRequest: {
      const std::string source = event.kind == K::Click ? "button" : "rigctl";
      if (!calibrating_) return requestCapture(source);
      if (solving_) return {{Action::Kind::Refuse, "the calibration is being computed"}};
      if (capturing_) return {{Action::Kind::Refuse, "a calibration shot is under way"}};
      capturing_ = true;
      return {{Action::Kind::StartCalibrationShot, source}};
    }
    case K::LongPress:
    case K::CalibrateRequest:
    case K::CalibrateFinish: {
      const bool finish =
          event.kind == K::CalibrateFinish || (event.kind == K::LongPress && calibrating_);
      if (finish) {
        if (!calibrating_) return {{Action::Kind::Refuse, "not in calibration mode"}};
        if (solving_) return {{Action::Kind::Refuse, "the calibration is being computed"}};
        if (finishQueued_) {
          return {{Action::Kind::Refuse, "the calibration is already queued after the shot"}};
        }
        // The user has said they are done: keep that and solve once the shot under way is in,
        // rather than refusing a press that came a moment too early and staying in the mode.
        if (capturing_) {
          finishQueued_ = true;
          return {};
        }
        solving_ = true;
        return {{Action::Kind::RunCalibration, ""}};
      }
      if (calibrating_) return {{Action::Kind::Refuse, "already in calibration mode"}};
      if (!started_) return {{Action::Kind::Refuse, "rigd is still starting"}};
      if (blockingFault()) return {{Action::Kind::Refuse, faultDetail_}};
      if (capturing_) return {{Action::Kind::Refuse, "a capture is under way"}};
      if (fault_ != Fault::None) setFault(Fault::None, "");
      calibrating_ = true;
      return {};
    }
    case K::CaptureDone: {
      capturing_ = false;
      ++pendingJobs_;
      return startQueued();
    }
    case K::CaptureFailed: {
      capturing_ = false;
      if (fault_ == Fault::None || fault_ == Fault::CaptureFailed || fault_ == Fault::JobFailed) {
        setFault(Fault::CaptureFailed, event.detail);
      }
      // Requests that were waiting behind this capture are answered, not dropped.
      std::vector<Action> refused;
      for (; queuedRequests_ > 0; --queuedRequests_) {
        refused.push_back({Action::Kind::Refuse, "the capture before failed: " + event.detail});
      }
      return refused;
    }
    case K::JobDone:
      if (pendingJobs_ > 0) --pendingJobs_;
      return {};
    case K::JobFailed:
      if (pendingJobs_ > 0) --pendingJobs_;
      if (fault_ == Fault::None) setFault(Fault::JobFailed, event.detail);
      return {};
    case K::JobsResumed:
      pendingJobs_ += event.count;
      return {};
    case K::CameraUnplugged:
      if (fault_ != Fault::StartupFailed) setFault(Fault::CameraMissing, event.detail);
      return {};
    case K::CameraReplugged:
      if (fault_ == Fault::CameraMissing) setFault(Fault::None, "");
      return {};
    case K::StorageFull:
      if (!blockingFault()) setFault(Fault::StorageFull, event.detail);
      return {};
    case K::StorageOk:
      if (fault_ == Fault::StorageFull) setFault(Fault::None, "");
      return {};
    case K::CalibrationShotDone:
    case K::CalibrationShotFailed:
      capturing_ = false;
      if (!finishQueued_) return {};
      finishQueued_ = false;
      solving_ = true;
      return {{Action::Kind::RunCalibration, "queued finish"}};
    case K::CalibrationDone:
      solving_ = false;
      calibrating_ = false;
      return {};
    case K::CalibrationFailed:
      solving_ = false;
      calibrating_ = false;
      if (!blockingFault()) setFault(Fault::CalibrationFailed, event.detail);
      return {};
  }
  return {};
}

drivers::LedPattern ledPatternFor(State state) {
  using drivers::LedPattern;
  switch (state) {
    case State::Starting:
      return LedPattern::blink(2000000000, 1000000000);
    case State::Idle:
      return LedPattern::on();
    case State::Capturing:
      return LedPattern::fastBlink();
    case State::Processing:
      return LedPattern::slowBlink();
    case State::Calibrating:
      return LedPattern::blink(500000000, 100000000);
    case State::Error:
      return LedPattern::errorFlash();
  }
  return LedPattern::off();
}

drivers::LedPattern refusedFlash() {
  return drivers::LedPattern::blink(100000000, 50000000);
}
drivers::LedPattern boardFoundFlash() {
  return drivers::LedPattern::on();
}
drivers::LedPattern boardMissingFlash() {
  return drivers::LedPattern::off();
}

}  // namespace rig::daemon
