// rigd's state machine: pure logic from events (button, captures, jobs, cameras, storage,
// rigctl) to the daemon's state, its LED pattern and the actions the event loop carries out.
#pragma once

#include <string>
#include <vector>

#include "drivers/led.h"

namespace rig::daemon {

enum class State { Starting, Idle, Capturing, Processing, Calibrating, Error };
const char* stateName(State state);

// Why the daemon is in State::Error. The first three last until their cause goes away (a
// replug, free space); the others are cleared by the next capture request.
enum class Fault {
  None,
  CameraMissing,
  StorageFull,
  StartupFailed,
  CaptureFailed,
  JobFailed,
  CalibrationFailed
};
const char* faultName(Fault fault);

struct Event {
  enum class Kind {
    StartupDone,    // cameras streaming, store recovered
    StartupFailed,  // detail: why
    Click,          // a short press (press + release before the long-press time)
    LongPress,
    CaptureRequest,         // rigctl capture
    CalibrateRequest,       // rigctl calibrate: enter calibration mode
    CalibrateFinish,        // rigctl calibrate --finish
    CaptureDone,            // a raw pair is in the inbox (one more job pending)
    CaptureFailed,          // detail: why (skew, camera, storage)
    JobDone,                // a pending job was processed and committed
    JobFailed,              // detail: why (that job is not pending any more)
    JobsResumed,            // count: inbox entries found at start
    CameraUnplugged,        // detail: which
    CameraReplugged,        // all cameras are streaming again
    StorageFull,            // detail: free / needed
    StorageOk,              // a periodic check found space again
    CalibrationShotDone,    // a checkerboard pair was kept (board found or not, in detail)
    CalibrationShotFailed,  // the pair could not be captured
    CalibrationDone,        // rig.yaml installed
    CalibrationFailed,      // detail: the quality gate's reason
  };
  Kind kind = Kind::Click;
  std::string detail;
  int count = 1;
};
const char* eventName(Event::Kind kind);

// What the loop must do after an event.
struct Action {
  enum class Kind {
    StartCapture,          // grab a synchronized pair and put it in the inbox
    StartCalibrationShot,  // grab a checkerboard pair for the calibration set
    RunCalibration,        // solve the rig from the calibration set
    Refuse,                // tell the requester (log, rigctl reply, LED flash): detail says why
  };
  Kind kind = Kind::StartCapture;
  std::string detail;
};

class StateMachine {
 public:
  explicit StateMachine(int queueLimit);

  // Applies one event; returns the actions to take, in order.
  std::vector<Action> handle(const Event& event);

  State state() const;
  Fault fault() const { return fault_; }
  const std::string& faultDetail() const { return faultDetail_; }
  // Raw captures waiting for processing or being processed.
  int pendingJobs() const { return pendingJobs_; }
  // Capture requests accepted but not started yet (a press during a capture).
  int queuedRequests() const { return queuedRequests_; }
  bool capturing() const { return capturing_; }
  bool calibrating() const { return calibrating_; }
  bool solving() const { return solving_; }
  // A finish asked for while a calibration shot was under way: solved when the shot is done.
  bool finishQueued() const { return finishQueued_; }
  int queueLimit() const { return queueLimit_; }

 private:
  std::vector<Action> requestCapture(const std::string& source);
  std::vector<Action> startQueued();
  void setFault(Fault fault, const std::string& detail);
  bool blockingFault() const;

  int queueLimit_;
  bool started_ = false;
  bool capturing_ = false;     // a capture (or calibration shot) is under way
  bool calibrating_ = false;   // calibration mode
  bool solving_ = false;       // the calibration is being computed
  bool finishQueued_ = false;  // solve as soon as the calibration shot under way is done
  int pendingJobs_ = 0;
  int queuedRequests_ = 0;
  Fault fault_ = Fault::None;
  std::string faultDetail_;
};

// One LED pattern per state (firmware/README.md has the table).
drivers::LedPattern ledPatternFor(State state);
// Short feedback shown over the state's pattern for about a second: a refused request, a
// calibration shot with the board found in both cameras, or not.
drivers::LedPattern refusedFlash();
drivers::LedPattern boardFoundFlash();
drivers::LedPattern boardMissingFlash();

}  // namespace rig::daemon
