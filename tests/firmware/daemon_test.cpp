// The whole daemon on the fakes: presses, bounce, queueing, unplug, skew, a full disk, rigctl,
// bracketing. Each test replays a small recording (64x128, no model) in a second or two.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>
#include <utility>

#include "calibration/rectification.h"
#include "calibration/rig_file.h"
#include "drivers/fake/fake_filesystem.h"
#include "firmware/rigd/control_server.h"
#include "firmware/rigd/daemon.h"
#include "firmware/rigd/replay_rig.h"
#include "firmware/storage/capture_store.h"
#include "pipeline/process/process.h"
#include "tests/firmware/rigd_fixture.h"

namespace {

using rig::daemon::Daemon;
using rig::daemon::DaemonOptions;
using rig::daemon::ReplayRig;
using rig::daemon::ReplayRigOptions;
using rig::daemon::State;
using rig::testing::LogCapture;
using rig::testing::RecordingSpec;
using rig::testing::TempDir;

std::vector<rig::storage::CaptureInfo> storedCaptures(const std::string& storage) {
  rig::storage::StoreOptions options;
  options.root = storage;
  return rig::storage::CaptureStore(options).list();
}

size_t entriesIn(const std::string& dir) {
  size_t n = 0;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator(dir, ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    ++n;
  }
  return n;
}

bool timelineHas(const rig::drivers::RecordingLed& led, const rig::drivers::LedPattern& p) {
  for (const auto& change : led.timeline()) {
    if (change.pattern == p) return true;
  }
  return false;
}

// Raw captures waiting in the store's inbox (complete entries only: no dot names).
int inboxEntries(const std::string& storage) {
  int n = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(storage + "/inbox", error)) {
    n += entry.path().filename().string()[0] != '.';
  }
  return n;
}

// Runs the daemon on a replay until the recording is over and its queue is empty.
int replay(const rig::daemon::DaemonConfig& config, ReplayRig& rig, Daemon*& out,
           DaemonOptions options = {}) {
  options.exitWhenDone = true;
  static std::unique_ptr<Daemon> keep;
  keep = std::make_unique<Daemon>(config, rig.hardware(), options);
  out = keep.get();
  return keep->run();
}

TEST(Rigd, PressGivesACompleteCaptureWithManifest) {
  TempDir dir("press");
  RecordingSpec spec;
  spec.frames = 30;
  spec.pressesAtMs = {700};
  rig::testing::writeRecording(dir / "rec", spec);
  const auto config = rig::testing::testConfig(dir.path());
  ReplayRigOptions ro;
  ro.speed = 2;
  ReplayRig rig(dir / "rec", ro);
  LogCapture log;
  Daemon* d = nullptr;
  ASSERT_EQ(replay(config, rig, d), 0) << d->startError();
  EXPECT_EQ(d->capturesCommitted(), 1);

  const auto captures = storedCaptures(config.storage);
  ASSERT_EQ(captures.size(), 1u);
  const auto verify = rig::storage::verifyCapture(captures[0].dir);
  EXPECT_TRUE(verify.ok()) << (verify.problems.empty() ? "" : verify.problems[0]);
  EXPECT_GT(verify.filesChecked, 10u);
  const auto& m = captures[0].manifest;
  ASSERT_TRUE(m.contains("capture")) << m.dump();
  // The bottom camera started 8 ms after the top one; the device clocks remove the jitter.
  EXPECT_NEAR(m["capture"]["skew_ms"].get<double>(), 8.0, 1.5);
  EXPECT_EQ(m["capture"]["top"]["identity"]["serial"], "TEST-top");
  EXPECT_EQ(m["capture"]["bottom"]["identity"]["serial"], "TEST-bottom");
  EXPECT_TRUE(m["capture"]["top"]["device_clock_used"].get<bool>());
  EXPECT_GE(m["capture"]["top"]["monotonic_ns"].get<int64_t>(), 5000000000 + 700000000);
  EXPECT_EQ(m["processing"]["model"], "none");
  EXPECT_TRUE(std::filesystem::exists(captures[0].dir + "/result/depth.exr"));
  EXPECT_TRUE(std::filesystem::exists(captures[0].dir + "/raw/top.png"));
  EXPECT_EQ(entriesIn(config.storage + "/inbox"), 0u);

  // The LED went idle -> capturing -> processing -> idle.
  std::vector<State> seen;
  for (const auto& change : rig.led().timeline()) {
    for (State s : {State::Starting, State::Idle, State::Capturing, State::Processing}) {
      if (change.pattern == rig::daemon::ledPatternFor(s) && (seen.empty() || seen.back() != s)) {
        seen.push_back(s);
      }
    }
  }
  const std::vector<State> expected = {State::Starting, State::Idle, State::Capturing,
                                       State::Processing, State::Idle};
  EXPECT_EQ(seen, expected);
}

TEST(Rigd, BouncingPressesGiveOneCaptureEach) {
  TempDir dir("bounce");
  RecordingSpec spec;
  spec.frames = 75;
  rig::testing::writeRecording(dir / "rec", spec);
  auto config = rig::testing::testConfig(dir.path());
  ReplayRigOptions ro;
  ro.speed = 2;
  const int64_t t0 = 5000000000;
  rig::drivers::ButtonScript script;
  for (int i = 0; i < 3; ++i) script.press(t0 + 700000000 + i * 1200000000LL, 150000000, 5000000);
  ro.script = script;
  ReplayRig rig(dir / "rec", ro);
  LogCapture log;
  Daemon* d = nullptr;
  ASSERT_EQ(replay(config, rig, d), 0) << d->startError();
  EXPECT_EQ(d->capturesCommitted(), 3);
  EXPECT_EQ(storedCaptures(config.storage).size(), 3u);
  int clicks = 0;
  for (const auto& line : log.lines()) clicks += line.find("on click") != std::string::npos;
  EXPECT_EQ(clicks, 3);
}

TEST(Rigd, PressDuringProcessingIsQueuedThenProcessed) {
  TempDir dir("queue");
  RecordingSpec spec;
  spec.frames = 45;
  spec.pressesAtMs = {700, 950, 1200};
  rig::testing::writeRecording(dir / "rec", spec);
  const auto config = rig::testing::testConfig(dir.path());
  ReplayRig rig(dir / "rec", {});
  LogCapture log;
  // The first job is held until the two later presses are in the inbox, so the overlap does
  // not depend on how fast this machine processes (it gives up after 30 s; the order check
  // below then fails).
  DaemonOptions options;
  bool firstJob = true;
  options.beforeJob = [&](const std::string&) {
    if (!std::exchange(firstJob, false)) return;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (inboxEntries(config.storage) < 3 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  Daemon* d = nullptr;
  ASSERT_EQ(replay(config, rig, d, options), 0) << d->startError();
  EXPECT_EQ(d->capturesCommitted(), 3);
  const auto captures = storedCaptures(config.storage);
  ASSERT_EQ(captures.size(), 3u);
  for (const auto& c : captures) EXPECT_TRUE(rig::storage::verifyCapture(c.dir).ok()) << c.dir;
  // The later presses were stored while the first capture was still being processed.
  const int secondStored = log.indexOf(captures[1].name + ": raw pair stored");
  const int firstProcessed = log.indexOf(captures[0].name + ": processed");
  ASSERT_GE(secondStored, 0);
  ASSERT_GE(firstProcessed, 0);
  EXPECT_LT(secondStored, firstProcessed);
  EXPECT_TRUE(log.contains("processing -> capturing on click"));
}

// Two presses, at 0.7 s and 3 s; a short press is acted on at its release (820 ms), the
// capture then waits for a third top frame after the press (#13 at ~878 ms), which is when the
// top camera goes away, for 0.6 s.
ReplayRigOptions unplugDuringTheFirstCapture() {
  ReplayRigOptions ro;
  const int64_t start = 5000000000;
  rig::drivers::ButtonScript script;
  script.press(start + 700000000, 100000000).press(start + 3000000000LL, 100000000);
  ro.script = script;
  ro.topFaults.unplugAtSequence = 13;
  ro.topFaults.replugAfterNs = 600000000;
  return ro;
}

TEST(Rigd, UnpluggedCameraIsAnErrorUntilReplugThenThePressWorks) {
  TempDir dir("unplug");
  RecordingSpec spec;
  spec.frames = 60;
  rig::testing::writeRecording(dir / "rec", spec);
  const auto config = rig::testing::testConfig(dir.path());
  ReplayRig rig(dir / "rec", unplugDuringTheFirstCapture());
  LogCapture log;
  Daemon* d = nullptr;
  ASSERT_EQ(replay(config, rig, d), 0) << d->startError();
  EXPECT_EQ(d->capturesFailed(), 1);
  EXPECT_EQ(d->capturesCommitted(), 1);
  EXPECT_TRUE(log.contains("stream lost: No such device"));
  EXPECT_TRUE(log.contains("-> error on ")) << "no error state on the unplug";
  EXPECT_TRUE(log.contains("error -> idle on camera-replugged"));
  EXPECT_TRUE(timelineHas(rig.led(), rig::daemon::ledPatternFor(State::Error)));
  const auto captures = storedCaptures(config.storage);
  ASSERT_EQ(captures.size(), 1u);
  EXPECT_GE(captures[0].manifest["capture"]["request_ns"].get<int64_t>(), 5000000000 + 2900000000);
  if (HasFailure()) {
    for (const auto& line : log.lines()) std::cerr << line << "\n";
  }
}

TEST(Rigd, SkewAboveTheBoundRetriesThenFailsClearly) {
  TempDir dir("skew");
  RecordingSpec spec;
  spec.frames = 45;
  spec.bottomOffsetMs = 30;
  spec.pressesAtMs = {700};
  rig::testing::writeRecording(dir / "rec", spec);
  auto config = rig::testing::testConfig(dir.path());
  config.maxSkewMs = 5;
  config.captureRetries = 2;
  ReplayRigOptions ro;
  ro.speed = 2;
  ReplayRig rig(dir / "rec", ro);
  LogCapture log;
  Daemon* d = nullptr;
  ASSERT_EQ(replay(config, rig, d), 0) << d->startError();
  EXPECT_EQ(d->capturesCommitted(), 0);
  EXPECT_EQ(d->capturesFailed(), 1);
  EXPECT_EQ(d->state(), State::Error);
  EXPECT_TRUE(log.contains("attempt 1: best skew 30."));
  EXPECT_TRUE(log.contains("attempt 2: best skew"));
  const auto status = d->status();
  EXPECT_EQ(status["fault"], "capture-failed");
  const std::string why = status["fault_detail"];
  EXPECT_NE(why.find("above the bound of 5.00 ms"), std::string::npos) << why;
  EXPECT_NE(why.find("after 3 attempts"), std::string::npos) << why;
  EXPECT_EQ(entriesIn(config.storage + "/inbox"), 0u);
  EXPECT_EQ(entriesIn(config.storage + "/captures"), 0u);
}

TEST(Rigd, FullDiskIsAClearErrorAndLeavesNothingPartial) {
  TempDir dir("full");
  RecordingSpec spec;
  spec.frames = 30;
  spec.pressesAtMs = {700};
  rig::testing::writeRecording(dir / "rec", spec);
  const auto config = rig::testing::testConfig(dir.path());
  rig::drivers::FakeFileSystem disk;
  disk.setCapacity(200 * 1024);
  DaemonOptions options;
  options.fileSystem = &disk;
  ReplayRigOptions ro;
  ro.speed = 2;
  ReplayRig rig(dir / "rec", ro);
  LogCapture log;
  Daemon* d = nullptr;
  ASSERT_EQ(replay(config, rig, d, options), 0) << d->startError();
  EXPECT_EQ(d->capturesCommitted(), 0);
  EXPECT_EQ(d->status()["fault"], "storage-full");
  EXPECT_TRUE(log.contains("error on storage-full"));
  EXPECT_TRUE(timelineHas(rig.led(), rig::daemon::ledPatternFor(State::Error)));
  EXPECT_EQ(entriesIn(config.storage + "/inbox"), 0u);
  EXPECT_EQ(entriesIn(config.storage + "/captures"), 0u);
}

// The results cannot be written (here every file is capped at 48 KiB, so the raw pair still
// goes into the store but the EXRs and points.ply do not): that is the store's failure, and the
// capture must stay in the inbox for the next start rather than be committed as "processing
// failed" and never processed again.
TEST(Rigd, AResultThatCannotBeWrittenStaysInTheInbox) {
  TempDir dir("result_write");
  RecordingSpec spec;
  spec.frames = 30;
  spec.pressesAtMs = {700};
  rig::testing::writeRecording(dir / "rec", spec);
  const auto config = rig::testing::testConfig(dir.path());
  rlimit original{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &original), 0);
  std::signal(SIGXFSZ, SIG_IGN);  // a write past the cap fails with EFBIG instead of killing us
  DaemonOptions options;
  options.beforeJob = [](const std::string&) {
    rlimit capped{48 * 1024, RLIM_INFINITY};
    setrlimit(RLIMIT_FSIZE, &capped);
  };
  ReplayRigOptions ro;
  ro.speed = 2;
  ReplayRig rig(dir / "rec", ro);
  LogCapture log;
  Daemon* d = nullptr;
  const int code = replay(config, rig, d, options);
  setrlimit(RLIMIT_FSIZE, &original);
  ASSERT_EQ(code, 0) << d->startError();
  EXPECT_EQ(d->capturesCommitted(), 0);
  EXPECT_TRUE(log.contains("storing failed: writing the results"));
  EXPECT_TRUE(log.contains("kept in the inbox for the next start"));
  EXPECT_EQ(entriesIn(config.storage + "/inbox"), 1u);
  EXPECT_EQ(entriesIn(config.storage + "/captures"), 0u);
}

TEST(Rigd, RigctlStatusCaptureListLast) {
  TempDir dir("rigctl");
  RecordingSpec spec;
  spec.frames = 150;  // 10 s: long enough for the requests below
  rig::testing::writeRecording(dir / "rec", spec);
  const auto config = rig::testing::testConfig(dir.path());
  ReplayRig rig(dir / "rec", {});
  LogCapture log;
  Daemon daemon(config, rig.hardware(), {});
  std::thread loop([&] { daemon.run(); });
  const std::string socket = config.socket;
  nlohmann::json status;
  for (int i = 0; i < 100; ++i) {  // until the loop is up
    try {
      status = rig::daemon::controlRequest(socket, {{"command", "status"}}, 2000);
      if (status["state"] == "idle") break;
    } catch (const std::exception&) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(status["state"], "idle") << status.dump();
  EXPECT_TRUE(status["cameras"]["top"]["streaming"].get<bool>());
  struct stat info {};
  ASSERT_EQ(::stat(socket.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0660u);

  const auto captured = rig::daemon::controlRequest(socket, {{"command", "capture"}}, 10000);
  ASSERT_TRUE(captured["ok"].get<bool>()) << captured.dump();
  const std::string name = captured["name"];
  for (int i = 0; i < 200; ++i) {
    status = rig::daemon::controlRequest(socket, {{"command", "status"}}, 2000);
    if (status["stored"] == 1) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(status["stored"], 1);
  const auto list = rig::daemon::controlRequest(socket, {{"command", "list"}}, 2000);
  ASSERT_EQ(list["captures"].size(), 1u);
  EXPECT_EQ(list["captures"][0]["name"], name);
  const auto last = rig::daemon::controlRequest(socket, {{"command", "last"}}, 2000);
  EXPECT_EQ(last["name"], name);
  EXPECT_TRUE(last["manifest"].contains("files"));
  const auto bad = rig::daemon::controlRequest(socket, {{"command", "explode"}}, 2000);
  EXPECT_FALSE(bad["ok"].get<bool>());
  daemon.requestStop();
  loop.join();
  EXPECT_FALSE(std::filesystem::exists(socket));
}

// One press replayed with 3 exposures 2 stops apart (25 / 100 / 400 x 100 us); returns the
// stored captures and the configuration used.
std::pair<std::vector<rig::storage::CaptureInfo>, rig::daemon::DaemonConfig> replayBracketed(
    const TempDir& dir, bool camerasIgnoreExposure) {
  RecordingSpec spec;
  spec.frames = 60;
  spec.pressesAtMs = {700};
  rig::testing::writeRecording(dir / "rec", spec);
  auto config = rig::testing::testConfig(dir.path());
  config.bracketing.exposures = 3;
  config.bracketing.stops = 2;
  ReplayRigOptions ro;
  ro.speed = 2;
  ro.topFaults.ignoresExposure = camerasIgnoreExposure;
  ro.bottomFaults.ignoresExposure = camerasIgnoreExposure;
  ReplayRig rig(dir / "rec", ro);
  LogCapture log;
  Daemon* d = nullptr;
  EXPECT_EQ(replay(config, rig, d), 0) << d->startError();
  return {storedCaptures(config.storage), config};
}

TEST(Rigd, BracketingStoresEveryExposureAndMergesHdr) {
  TempDir dir("bracket");
  const auto [captures, config] = replayBracketed(dir, false);
  ASSERT_EQ(captures.size(), 1u);
  const auto& capture = captures[0].manifest["capture"];
  ASSERT_EQ(capture["exposures"].size(), 3u);
  EXPECT_EQ(capture["exposures"][0]["exposure_time_100us"], 25);
  EXPECT_EQ(capture["exposures"][1]["exposure_time_100us"], 100);
  EXPECT_EQ(capture["exposures"][2]["exposure_time_100us"], 400);
  EXPECT_TRUE(std::filesystem::exists(captures[0].dir + "/raw/top_e2.png"));
  EXPECT_NE(captures[0].manifest["processing"]["hdr"].get<std::string>().find("debevec merge"),
            std::string::npos);
  EXPECT_FALSE(captures[0].manifest["processing"].contains("error"));
  // The result records the settings that change its numbers, as `rig process`'s does.
  std::ifstream resultManifest(captures[0].dir + "/result/manifest.json");
  ASSERT_TRUE(resultManifest.good()) << captures[0].manifest["processing"].dump();
  const nlohmann::json parameters = nlohmann::json::parse(resultManifest)["parameters"];
  const rig::process::ProcessOptions defaults;
  EXPECT_EQ(parameters["net"]["detail"].get<double>(), defaults.netDetail);
  EXPECT_EQ(parameters["net"]["height"].get<int>(), defaults.netHeight);
  EXPECT_EQ(parameters["refine"]["pull"].get<double>(), defaults.refine.pull);
  EXPECT_EQ(parameters["refine"]["unexplained_on"].get<std::string>(), "floors");
  EXPECT_EQ(parameters["matcher"].get<std::string>(), "sgm");
  EXPECT_EQ(parameters["map_height"].get<int>(), config.processHeight);
  EXPECT_TRUE(parameters.contains("hdr"));
  EXPECT_TRUE(rig::storage::verifyCapture(captures[0].dir).ok());
}

// A bracketed capture that fails midway (the top camera unplugs during a step) must not leave
// the cameras at that step's exposure: the next capture is centred on the locked one again.
TEST(Rigd, AFailedBracketDoesNotShiftTheNextCapturesExposures) {
  TempDir dir("bracket_drift");
  RecordingSpec spec;
  spec.frames = 90;
  rig::testing::writeRecording(dir / "rec", spec);
  auto config = rig::testing::testConfig(dir.path());
  config.bracketing.exposures = 3;
  config.bracketing.stops = 2;
  ReplayRig rig(dir / "rec", unplugDuringTheFirstCapture());
  LogCapture log;
  Daemon* d = nullptr;
  ASSERT_EQ(replay(config, rig, d), 0) << d->startError();
  EXPECT_EQ(d->capturesFailed(), 1);
  const auto captures = storedCaptures(config.storage);
  ASSERT_EQ(captures.size(), 1u);
  const auto& exposures = captures[0].manifest["capture"]["exposures"];
  ASSERT_EQ(exposures.size(), 3u);
  EXPECT_EQ(exposures[0]["exposure_time_100us"], 25);
  EXPECT_EQ(exposures[1]["exposure_time_100us"], 100) << "the centre drifted";
  EXPECT_EQ(exposures[2]["exposure_time_100us"], 400);
}

// A camera that ignores the exposure control sends one picture three times: nothing to merge,
// so the capture is processed from its locked exposure and says why.
TEST(Rigd, BracketingOnACameraThatIgnoresExposureFallsBackToOneFrame) {
  TempDir dir("bracket_ignored");
  const auto [captures, config] = replayBracketed(dir, true);
  ASSERT_EQ(captures.size(), 1u);
  const auto& processing = captures[0].manifest["processing"];
  EXPECT_FALSE(processing.contains("error")) << processing.dump();
  ASSERT_TRUE(processing.contains("hdr"));
  EXPECT_NE(processing["hdr"].get<std::string>().find("not merged"), std::string::npos)
      << processing["hdr"];
  EXPECT_TRUE(std::filesystem::exists(captures[0].dir + "/result/reflectance_refined.exr"));
  EXPECT_TRUE(std::filesystem::exists(captures[0].dir + "/raw/top_e2.png"));
  EXPECT_TRUE(rig::storage::verifyCapture(captures[0].dir).ok());
}

// A rig.yaml for two 64-row dual-fisheye frames whose cameras carry these serials.
void writeRigFor(const std::string& path, const std::string& topSerial,
                 const std::string& bottomSerial) {
  rig::calibration::RigCalibration rig;
  rig.date = "2026-12-24T00:00:00Z";
  for (auto* camera : {&rig.top, &rig.bottom}) {
    camera->serial = camera == &rig.top ? topSerial : bottomSerial;
    camera->frameWidth = 128;
    camera->frameHeight = 64;
    for (auto* lens : {&camera->front, &camera->rear}) {
      lens->fovDegrees = 195;
      lens->focal = 18;
      lens->centre = {lens == &camera->front ? 32.0 : 96.0, 32.0};
    }
  }
  rig.bottomToTopTranslation = {0, 0.2, 0};
  rig.baselineMetres = 0.2;
  const auto rectification =
      rig::calibration::rectifyingRotations(rig.bottomToTopRotation, rig.bottomToTopTranslation);
  rig.topRectification = rectification.top;
  rig.bottomRectification = rectification.bottom;
  rig::calibration::writeRigFile(path, rig);
}

// One press replayed with a rig.yaml (writeRigFor) naming these serials; the stored captures.
std::vector<rig::storage::CaptureInfo> replayOnePressWithRigFile(const TempDir& dir,
                                                                 const std::string& topSerial,
                                                                 const std::string& bottomSerial) {
  RecordingSpec spec;
  spec.frames = 30;
  spec.pressesAtMs = {700};
  rig::testing::writeRecording(dir / "rec", spec);
  auto config = rig::testing::testConfig(dir.path());
  config.calibration = dir / "rig.yaml";
  writeRigFor(config.calibration, topSerial, bottomSerial);
  ReplayRigOptions ro;
  ro.speed = 2;
  ReplayRig rig(dir / "rec", ro);
  LogCapture log;
  Daemon* d = nullptr;
  EXPECT_EQ(replay(config, rig, d), 0) << d->startError();
  return storedCaptures(config.storage);
}

// A calibration made for other cameras (a camera swapped since) is not applied: the pair is
// kept raw with the reason instead of being stitched with another camera's lens model.
TEST(Rigd, ARigFileForOtherCamerasIsNotApplied) {
  TempDir dir("other_cameras");
  const auto captures = replayOnePressWithRigFile(dir, "OTHER-TOP", "TEST-bottom");
  ASSERT_EQ(captures.size(), 1u);
  const std::string error = captures[0].manifest["processing"].value("error", std::string());
  EXPECT_NE(error.find("calibrates top camera OTHER-TOP, this pair was taken with TEST-top"),
            std::string::npos)
      << error;
  EXPECT_FALSE(std::filesystem::exists(captures[0].dir + "/result"));
  EXPECT_TRUE(std::filesystem::exists(captures[0].dir + "/raw/top.png"));
}

// The same rig.yaml for these cameras: the frames are stitched with it and processed.
TEST(Rigd, ARigFileForTheseCamerasStitchesAndProcesses) {
  TempDir dir("these_cameras");
  const auto captures = replayOnePressWithRigFile(dir, "TEST-top", "TEST-bottom");
  ASSERT_EQ(captures.size(), 1u);
  const auto& processing = captures[0].manifest["processing"];
  EXPECT_FALSE(processing.contains("error")) << processing.dump();
  EXPECT_TRUE(processing.contains("stitched"));
  EXPECT_DOUBLE_EQ(processing["baseline_m"].get<double>(), 0.2);
  EXPECT_TRUE(std::filesystem::exists(captures[0].dir + "/result/reflectance_refined.exr"));
}

TEST(Rigd, CalibrationModeKeepsShotsAndRefusesAFailedSolve) {
  TempDir dir("calib");
  RecordingSpec spec;
  spec.frames = 120;
  rig::testing::writeRecording(dir / "rec", spec);
  auto config = rig::testing::testConfig(dir.path());
  config.calibration = dir / "rig.yaml";
  ReplayRigOptions ro;
  ro.speed = 2;
  const int64_t t0 = 5000000000;
  rig::drivers::ButtonScript script;
  script
      .press(t0 + 700000000, 2000000000)      // long: enter calibration mode
      .press(t0 + 3500000000LL, 100000000)    // short: one checkerboard pair
      .press(t0 + 4500000000LL, 2000000000);  // long: solve
  ro.script = script;
  ReplayRig rig(dir / "rec", ro);
  LogCapture log;
  Daemon* d = nullptr;
  ASSERT_EQ(replay(config, rig, d), 0) << d->startError();
  EXPECT_TRUE(log.contains("idle -> calibrating on long-press"));
  EXPECT_TRUE(log.contains("shot 1: board missing in both cameras"));
  EXPECT_TRUE(std::filesystem::exists(config.storage + "/calibration-shots/top_00.png"));
  EXPECT_TRUE(std::filesystem::exists(config.storage + "/calibration-shots/bottom_00.png"));
  // The noise images hold no board: the solver refuses, nothing is installed, the daemon says so.
  EXPECT_TRUE(log.contains("calibrating -> error on calibration-failed: calibration refused"));
  // Refused by the solve (exit 1), not by its command line (exit 2): the arguments rigd passes,
  // the cameras' serials among them, are ones rig calibrate takes.
  EXPECT_TRUE(log.contains("calibrate exit 1)"));
  EXPECT_FALSE(std::filesystem::exists(config.calibration));
  EXPECT_FALSE(std::filesystem::exists(config.calibration + ".new"));
  EXPECT_EQ(d->status()["fault"], "calibration-failed");
  EXPECT_TRUE(timelineHas(rig.led(), rig::daemon::ledPatternFor(State::Calibrating)));
  EXPECT_TRUE(timelineHas(rig.led(), rig::daemon::boardMissingFlash()));
  EXPECT_EQ(d->capturesCommitted(), 0);
  if (HasFailure()) {
    for (const auto& line : log.lines()) std::cerr << line << "\n";
  }
}

// The long press that finishes calibration comes while the shot before it is still waiting for
// frames (a gap in both recordings): it is kept and the solve runs after the shot, instead of
// being refused and leaving the rig in calibration mode.
TEST(Rigd, AFinishDuringACalibrationShotSolvesAfterIt) {
  TempDir dir("calib-queued");
  RecordingSpec spec;
  spec.frames = 120;  // 15 fps: 8 s
  rig::testing::writeRecording(dir / "rec", spec);
  auto config = rig::testing::testConfig(dir.path());
  config.calibration = dir / "rig.yaml";
  ReplayRigOptions ro;
  ro.speed = 2;
  // No frames from 3.53 s to 6.33 s: the shot asked for at 3.5 s is taken at 6.4 s.
  for (uint64_t k = 53; k <= 95; ++k) {
    ro.topFaults.dropSequences.insert(k);
    ro.bottomFaults.dropSequences.insert(k);
  }
  const int64_t t0 = 5000000000;
  rig::drivers::ButtonScript script;
  script
      .press(t0 + 700000000, 2000000000)      // long: enter calibration mode
      .press(t0 + 3500000000LL, 100000000)    // short: one checkerboard pair
      .press(t0 + 3700000000LL, 2000000000);  // long at 5.2 s, while the shot waits: solve
  ro.script = script;
  ReplayRig rig(dir / "rec", ro);
  LogCapture log;
  Daemon* d = nullptr;
  ASSERT_EQ(replay(config, rig, d), 0) << d->startError();
  EXPECT_TRUE(log.contains("finish kept: solving once the shot under way is done"));
  EXPECT_FALSE(log.contains("request refused"));
  EXPECT_TRUE(log.contains("shot 1: board missing in both cameras"));
  EXPECT_TRUE(log.contains("calibrating -> error on calibration-failed: calibration refused"));
  EXPECT_EQ(d->status()["fault"], "calibration-failed");
  EXPECT_FALSE(std::filesystem::exists(config.calibration));
  // The solve saw the shot: it ran after it, not before.
  size_t shotLine = 0, solveLine = 0;
  for (size_t i = 0; i < log.lines().size(); ++i) {
    if (log.lines()[i].find("shot 1:") != std::string::npos) shotLine = i + 1;
    if (log.lines()[i].find("calibration-failed") != std::string::npos && !solveLine) {
      solveLine = i + 1;
    }
  }
  EXPECT_GT(shotLine, 0u);
  EXPECT_GT(solveLine, shotLine);
  if (HasFailure()) {
    for (const auto& line : log.lines()) std::cerr << line << "\n";
  }
}

// The same over rigctl: `calibrate --finish` sent while the shot waits for frames is answered
// when the solve is done (here: refused, the noise images hold no board), after the shot's own
// answer.
TEST(Rigd, RigctlFinishDuringAShotIsAnsweredAfterTheSolve) {
  TempDir dir("rigctl-calib");
  RecordingSpec spec;
  spec.frames = 180;  // 12 s at 15 fps
  rig::testing::writeRecording(dir / "rec", spec);
  auto config = rig::testing::testConfig(dir.path());
  config.calibration = dir / "rig.yaml";
  ReplayRigOptions ro;
  // No frames from 3 s to 5.2 s of the recording (the replay clock runs from the rig's
  // construction at real speed): a shot asked for at 3.3 s waits 2 s for its pair (within the
  // capture's 3 s frame timeout).
  for (uint64_t k = 45; k <= 78; ++k) {
    ro.topFaults.dropSequences.insert(k);
    ro.bottomFaults.dropSequences.insert(k);
  }
  const auto start = std::chrono::steady_clock::now();
  ReplayRig rig(dir / "rec", ro);
  LogCapture log;
  Daemon daemon(config, rig.hardware(), {});
  std::thread loop([&] { daemon.run(); });
  const std::string socket = config.socket;
  auto request = [&](const nlohmann::json& r, int timeoutMs = 2000) {
    return rig::daemon::controlRequest(socket, r, timeoutMs);
  };
  nlohmann::json status;
  for (int i = 0; i < 100; ++i) {
    try {
      status = request({{"command", "status"}});
      if (status["state"] == "idle") break;
    } catch (const std::exception&) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(status["state"], "idle") << status.dump();
  ASSERT_TRUE(request({{"command", "calibrate"}})["ok"].get<bool>());
  if (std::chrono::steady_clock::now() - start > std::chrono::milliseconds(3000)) {
    daemon.requestStop();
    loop.join();
    GTEST_SKIP() << "rigd took longer than the recording's first 3 s to start";
  }
  std::this_thread::sleep_until(start + std::chrono::milliseconds(3300));
  nlohmann::json shot, finish;
  std::thread shooter([&] { shot = request({{"command", "capture"}}, 20000); });
  for (int i = 0; i < 40 && !request({{"command", "status"}})["capturing"].get<bool>(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  ASSERT_TRUE(request({{"command", "status"}})["capturing"].get<bool>());
  std::thread finisher([&] {
    finish = request({{"command", "calibrate"}, {"finish", true}}, 30000);
  });
  bool queuedSeen = false;  // status shows the kept finish while the shot still waits
  for (int i = 0; i < 40 && !queuedSeen; ++i) {
    const auto now = request({{"command", "status"}});
    queuedSeen = now.value("calibration_finish_queued", false) && now["capturing"].get<bool>();
    if (!queuedSeen) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  EXPECT_TRUE(queuedSeen);
  shooter.join();
  finisher.join();
  daemon.requestStop();
  loop.join();
  EXPECT_TRUE(shot["ok"].get<bool>()) << shot.dump();
  EXPECT_EQ(shot["shot"], 1);
  EXPECT_FALSE(finish["ok"].get<bool>()) << finish.dump();
  EXPECT_NE(finish.value("error", std::string()).find("calibration refused"), std::string::npos)
      << finish.dump();
  EXPECT_TRUE(log.contains("finish kept: solving once the shot under way is done"));
  EXPECT_FALSE(log.contains("request refused"));
  EXPECT_FALSE(std::filesystem::exists(config.calibration));
  if (HasFailure()) {
    for (const auto& line : log.lines()) std::cerr << line << "\n";
  }
}

}  // namespace
