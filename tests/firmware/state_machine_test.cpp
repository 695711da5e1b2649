// rigd's state machine: transitions on each event, queued and refused requests, faults, LEDs.
#include <gtest/gtest.h>

#include <set>

#include "firmware/rigd/state_machine.h"

namespace {

using rig::daemon::Action;
using rig::daemon::Event;
using rig::daemon::Fault;
using rig::daemon::State;
using rig::daemon::StateMachine;
using K = Event::Kind;

std::vector<Action> send(StateMachine& m, K kind, const std::string& detail = "") {
  return m.handle(Event{kind, detail, 1});
}

StateMachine started(int limit = 3) {
  StateMachine m(limit);
  send(m, K::StartupDone);
  return m;
}

TEST(RigdStateMachine, StartsThenIdles) {
  StateMachine m(3);
  EXPECT_EQ(m.state(), State::Starting);
  const auto refused = send(m, K::Click);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].kind, Action::Kind::Refuse);
  send(m, K::StartupDone);
  EXPECT_EQ(m.state(), State::Idle);
}

TEST(RigdStateMachine, PressCapturesThenProcesses) {
  StateMachine m = started();
  const auto actions = send(m, K::Click);
  ASSERT_EQ(actions.size(), 1u);
  EXPECT_EQ(actions[0].kind, Action::Kind::StartCapture);
  EXPECT_EQ(m.state(), State::Capturing);
  EXPECT_TRUE(send(m, K::CaptureDone).empty());
  EXPECT_EQ(m.state(), State::Processing);
  EXPECT_EQ(m.pendingJobs(), 1);
  send(m, K::JobDone);
  EXPECT_EQ(m.state(), State::Idle);
  EXPECT_EQ(m.pendingJobs(), 0);
}

TEST(RigdStateMachine, PressDuringProcessingAndCaptureIsQueued) {
  StateMachine m = started(3);
  send(m, K::Click);
  send(m, K::CaptureDone);                  // job 1 processing
  ASSERT_EQ(send(m, K::Click).size(), 1u);  // capture 2 starts at once
  EXPECT_EQ(m.state(), State::Capturing);
  EXPECT_TRUE(send(m, K::Click).empty());  // capture 3 waits for capture 2
  EXPECT_EQ(m.queuedRequests(), 1);
  const auto refused = send(m, K::CaptureRequest);  // 1 job + 1 capture + 1 queued = limit
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].kind, Action::Kind::Refuse);
  EXPECT_NE(refused[0].detail.find("queue full"), std::string::npos);
  const auto next = send(m, K::CaptureDone);  // capture 2 stored -> queued capture 3 starts
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].kind, Action::Kind::StartCapture);
  EXPECT_EQ(m.queuedRequests(), 0);
  send(m, K::CaptureDone);
  EXPECT_EQ(m.pendingJobs(), 3);
  for (int i = 0; i < 3; ++i) send(m, K::JobDone);
  EXPECT_EQ(m.state(), State::Idle);
}

TEST(RigdStateMachine, FailedCaptureIsErrorClearedByNextPress) {
  StateMachine m = started();
  send(m, K::Click);
  EXPECT_TRUE(send(m, K::Click).empty());  // queued behind the failing capture
  const auto refused = send(m, K::CaptureFailed, "skew 40 ms above 33 ms");
  ASSERT_EQ(refused.size(), 1u);  // the queued request is answered, not dropped
  EXPECT_EQ(refused[0].kind, Action::Kind::Refuse);
  EXPECT_EQ(m.state(), State::Error);
  EXPECT_EQ(m.fault(), Fault::CaptureFailed);
  EXPECT_EQ(m.faultDetail(), "skew 40 ms above 33 ms");
  const auto retry = send(m, K::Click);
  ASSERT_EQ(retry.size(), 1u);
  EXPECT_EQ(retry[0].kind, Action::Kind::StartCapture);
  EXPECT_EQ(m.state(), State::Capturing);
}

TEST(RigdStateMachine, UnplugBlocksUntilReplug) {
  StateMachine m = started();
  send(m, K::Click);
  send(m, K::CameraUnplugged, "top camera unplugged");
  send(m, K::CaptureFailed, "top camera unplugged during the capture");
  EXPECT_EQ(m.state(), State::Error);
  EXPECT_EQ(m.fault(), Fault::CameraMissing);  // the cause, not the consequence
  const auto refused = send(m, K::Click);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].kind, Action::Kind::Refuse);
  EXPECT_EQ(refused[0].detail, "top camera unplugged");
  send(m, K::CameraReplugged);
  EXPECT_EQ(m.state(), State::Idle);
  EXPECT_EQ(send(m, K::Click)[0].kind, Action::Kind::StartCapture);
}

TEST(RigdStateMachine, StorageFullUntilSpaceOrRetry) {
  StateMachine m = started();
  send(m, K::Click);
  send(m, K::StorageFull, "12 MB free, 80 MB needed");
  send(m, K::CaptureFailed, "storage full");
  EXPECT_EQ(m.fault(), Fault::StorageFull);
  send(m, K::StorageOk);
  EXPECT_EQ(m.state(), State::Idle);
  // A press while full retries the space check rather than being refused.
  send(m, K::StorageFull, "still full");
  EXPECT_EQ(send(m, K::Click)[0].kind, Action::Kind::StartCapture);
}

TEST(RigdStateMachine, CalibrationMode) {
  StateMachine m = started();
  EXPECT_TRUE(send(m, K::LongPress).empty());
  EXPECT_EQ(m.state(), State::Calibrating);
  const auto shot = send(m, K::Click);
  ASSERT_EQ(shot.size(), 1u);
  EXPECT_EQ(shot[0].kind, Action::Kind::StartCalibrationShot);
  EXPECT_EQ(send(m, K::Click)[0].kind, Action::Kind::Refuse);  // one shot at a time
  send(m, K::CalibrationShotDone);
  EXPECT_EQ(m.state(), State::Calibrating);
  EXPECT_EQ(send(m, K::LongPress)[0].kind, Action::Kind::RunCalibration);
  EXPECT_EQ(send(m, K::Click)[0].kind, Action::Kind::Refuse);
  send(m, K::CalibrationFailed, "RMS 3.1 px above 1 px");
  EXPECT_EQ(m.state(), State::Error);
  EXPECT_EQ(m.fault(), Fault::CalibrationFailed);
  // rigctl enters and finishes it too; a finish outside the mode is refused.
  EXPECT_EQ(send(m, K::CalibrateFinish)[0].kind, Action::Kind::Refuse);
  EXPECT_TRUE(send(m, K::CalibrateRequest).empty());
  EXPECT_EQ(m.state(), State::Calibrating);
  EXPECT_EQ(send(m, K::CalibrateRequest)[0].kind, Action::Kind::Refuse);
  EXPECT_EQ(send(m, K::CalibrateFinish)[0].kind, Action::Kind::RunCalibration);
  send(m, K::CalibrationDone);
  EXPECT_EQ(m.state(), State::Idle);
}

// A finish that comes while a shot is under way is kept and solved after it, not refused (a
// refused long press left the rig in calibration mode with the user believing it was solving).
TEST(RigdStateMachine, FinishDuringAShotSolvesAfterIt) {
  for (const auto shotEnd : {K::CalibrationShotDone, K::CalibrationShotFailed}) {
    StateMachine m = started();
    send(m, K::LongPress);
    ASSERT_EQ(send(m, K::Click)[0].kind, Action::Kind::StartCalibrationShot);
    EXPECT_TRUE(send(m, K::LongPress).empty());
    EXPECT_TRUE(m.finishQueued());
    EXPECT_EQ(m.state(), State::Calibrating);
    // Only one finish is kept; a shot or another finish meanwhile is refused.
    EXPECT_EQ(send(m, K::CalibrateFinish)[0].kind, Action::Kind::Refuse);
    EXPECT_EQ(send(m, K::Click)[0].kind, Action::Kind::Refuse);
    const auto after = send(m, shotEnd);
    ASSERT_EQ(after.size(), 1u);
    EXPECT_EQ(after[0].kind, Action::Kind::RunCalibration);
    EXPECT_FALSE(m.finishQueued());
    EXPECT_EQ(send(m, K::Click)[0].kind, Action::Kind::Refuse);  // solving
    send(m, K::CalibrationDone);
    EXPECT_EQ(m.state(), State::Idle);
  }
  // Without a queued finish the end of a shot starts nothing.
  StateMachine m = started();
  send(m, K::CalibrateRequest);
  send(m, K::Click);
  EXPECT_TRUE(send(m, K::CalibrationShotDone).empty());
  EXPECT_EQ(m.state(), State::Calibrating);
}

TEST(RigdStateMachine, ResumedJobsProcess) {
  StateMachine m(8);
  m.handle(Event{K::JobsResumed, "", 2});
  send(m, K::StartupDone);
  EXPECT_EQ(m.state(), State::Processing);
  send(m, K::JobFailed, "bad pair");
  EXPECT_EQ(m.fault(), Fault::JobFailed);
  EXPECT_EQ(m.pendingJobs(), 1);
}

TEST(RigdStateMachine, OneDistinctLedPatternPerState) {
  std::vector<rig::drivers::LedPattern> patterns;
  for (State s : {State::Starting, State::Idle, State::Capturing, State::Processing,
                  State::Calibrating, State::Error}) {
    const auto p = rig::daemon::ledPatternFor(s);
    for (const auto& other : patterns) EXPECT_NE(p, other) << rig::daemon::stateName(s);
    patterns.push_back(p);
  }
  for (const auto& p : patterns) EXPECT_NE(p, rig::daemon::refusedFlash());
}

}  // namespace
