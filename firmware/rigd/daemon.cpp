// rigd's event loop: startup and recovery, the poll loop, and every handler that feeds the
// state machine and carries out its actions.
#include "firmware/rigd/daemon.h"

#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <deque>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "firmware/rigd/calibration_session.h"
#include "firmware/rigd/camera_stream.h"
#include "firmware/rigd/control_server.h"
#include "firmware/rigd/daemon_log.h"
#include "firmware/rigd/job_runner.h"
#include "firmware/rigd/locked_store.h"
#include "firmware/rigd/loop_queue.h"
#include "firmware/rigd/pair_capture.h"
#include "firmware/rigd/systemd_notify.h"
#include "pipeline/core/error.h"
#include "pipeline/core/task_threads.h"

namespace rig::daemon {
namespace {

using drivers::LogLevel;

void info(const std::string& category, const std::string& text) {
  logTo(category, LogLevel::Info, text);
}
void warn(const std::string& category, const std::string& text) {
  logTo(category, LogLevel::Warning, text);
}
void fail(const std::string& category, const std::string& text) {
  logTo(category, LogLevel::Error, text);
}

std::string encodePng(const cv::Mat& rgb, const std::string& what) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", bgr, bytes)) throw rig::Error(what + ": cannot encode as PNG");
  return std::string(bytes.begin(), bytes.end());
}

// A button request as the loop tracks it: who asked, when (on the cameras' clock).
struct Request {
  std::string source;  // "button", "rigctl"
  int64_t atNs = 0;
  std::optional<ControlServer::ClientId> client;
};

}  // namespace

struct Daemon::Impl {
  Impl(DaemonConfig c, Hardware h, DaemonOptions o)
      : config(std::move(c)),
        hw(std::move(h)),
        options(o),
        machine(config.queueLimit),
        fs(options.fileSystem ? *options.fileSystem : drivers::posixFileSystem()),
        store(makeStoreOptions(), fs),
        locked(store),
        topStream("top", *hw.top, streamSettings(), streamCallbacks("top")),
        bottomStream("bottom", *hw.bottom, streamSettings(), streamCallbacks("bottom")),
        jobs(locked, jobSettings(),
             [this](const JobOutcome& o) { queue.post([this, o] { onJobDone(o); }); }),
        control(config.socket),
        calibration(config.storage + "/calibration-shots",
                    parseBoard(config.calibrationBoard, config.calibrationSquareM)) {}

  storage::StoreOptions makeStoreOptions() const {
    storage::StoreOptions s;
    s.root = config.storage;
    s.queueLimit = config.queueLimit;
    s.reserveBytes = static_cast<uint64_t>(config.reserveMb * 1024 * 1024);
    return s;
  }
  StreamSettings streamSettings() const {
    StreamSettings s;
    s.width = config.cameraWidth;
    s.height = config.cameraHeight;
    return s;
  }
  CameraStream::Callbacks streamCallbacks(const std::string& role) {
    CameraStream::Callbacks callbacks;
    callbacks.unplugged = [this, role](const std::string& why) {
      queue.post([this, why] { feed({Event::Kind::CameraUnplugged, why, 1}); });
    };
    callbacks.replugged = [this] { queue.post([this] { onCameraBack(); }); };
    return callbacks;
  }
  JobSettings jobSettings() const {
    JobSettings s;
    s.processHeight = config.processHeight;
    s.model = config.model;
    s.baselineM = config.baselineM;
    s.threads = config.threads;
    s.shadingProbeSpacing = config.shadingProbeSpacing;
    s.calibration = config.calibration;
    s.beforeJob = options.beforeJob;
    return s;
  }

  // ---- startup ---------------------------------------------------------------------------
  void startUp();
  void lockExposure();
  // ---- the loop --------------------------------------------------------------------------
  int loop();
  void tick();
  // The machine's transition for `event`, logged when the state changes.
  std::vector<Action> handle(const Event& event);
  void feed(const Event& event);
  void act(const Action& action);
  void updateOutputs();
  void flash(const drivers::LedPattern& pattern);
  // ---- handlers --------------------------------------------------------------------------
  void onButton(const drivers::ButtonEvent& event);
  void onCameraBack();
  void onControl(const nlohmann::json& request, ControlServer::ClientId id);
  void accept(Request request, Event::Kind kind);
  void startCapture(const Request& request);
  void startCalibrationShot(const Request& request);
  void runCalibration();
  void onCaptureDone(const std::string& name, const nlohmann::json& summary);
  void onCaptureFailed(const std::string& why, bool storageFull);
  void onJobDone(const JobOutcome& outcome);
  uint64_t captureBytesEstimate() const;
  nlohmann::json statusJson() const;
  bool allCamerasStreaming() const { return topStream.streaming() && bottomStream.streaming(); }
  void buttonReader();

  DaemonConfig config;
  Hardware hw;
  DaemonOptions options;
  LoopQueue queue;
  StateMachine machine;
  drivers::FileSystem& fs;
  storage::CaptureStore store;
  LockedStore locked;
  CameraStream topStream, bottomStream;
  JobRunner jobs;
  ControlServer control;
  CalibrationSession calibration;
  SystemdNotifier notifier;
  TaskThreads captureWorker;  // one thread: blocking capture work never runs on the loop
  std::thread buttonThread;
  std::atomic<bool> stopping{false};
  std::atomic<int64_t> buttonHeartbeatNs{0};
  std::atomic<bool> buttonDone{false};

  std::deque<Request> waiting;    // accepted capture requests not started yet
  std::optional<Request> active;  // the capture (or calibration shot) under way
  std::optional<ControlServer::ClientId> calibrationClient;
  std::optional<int64_t> pressNs;  // button held since
  bool longSeen = false;
  int64_t maxSkewNs = 0;
  drivers::LedPattern shownPattern = drivers::LedPattern::off();
  bool ledShown = false;
  int64_t flashUntilNs = 0;
  int64_t lastWatchdogNs = 0;
  int64_t lastStorageCheckNs = 0;
  int committed = 0, processed = 0, failedCaptures = 0, failedJobs = 0, refused = 0;
  std::string lastCapture, lastError;
  std::string startError;
  bool exposureLocked = false;
};

// ---- startup ------------------------------------------------------------------------------

void Daemon::Impl::startUp() {
  if (hw.led) {
    if (int e = hw.led->open()) warn("led", drivers::errorText("cannot open the status LED", e));
  }
  updateOutputs();
  // The store first: leftovers of a crash are reported and removed, the inbox resumed.
  const storage::RecoveryReport report =
      locked.with([](storage::CaptureStore& s) { return s.recover(); });
  info("storage", config.storage + ": " + report.summary());
  for (const auto& leftover : report.removed) {
    warn("storage", "removed crash leftover " + leftover.path + " (" +
                        std::to_string(leftover.bytes) + " bytes)");
  }
  for (const auto& damaged : report.damaged) warn("storage", "moved damaged entry " + damaged);
  jobs.start();  // loads the model: a bad process.model stops here
  control.open();
  info("control", "listening on " + control.path());

  std::string error;
  const bool topUp = topStream.start(error) == 0;
  if (!topUp) warn("camera", error + " (waiting for it)");
  const bool bottomUp = bottomStream.start(error) == 0;
  if (!bottomUp) warn("camera", error + " (waiting for it)");
  maxSkewNs = config.maxSkewMs ? static_cast<int64_t>(*config.maxSkewMs * 1e6)
                               : defaultMaxSkewNs(topStream.mode());
  captureWorker.grow(1);
  if (hw.button) {
    if (int e = hw.button->open()) {
      warn("button", drivers::errorText("cannot open the button (rigctl still works)", e));
    } else {
      buttonThread = std::thread([this] { buttonReader(); });
    }
  }
  if (!report.pending.empty()) {
    info("jobs", "resuming " + std::to_string(report.pending.size()) + " pending capture(s)");
    feed({Event::Kind::JobsResumed, "", static_cast<int>(report.pending.size())});
    for (const auto& name : report.pending) jobs.submit(name);
  }
  feed({Event::Kind::StartupDone, "", 1});
  if (!topUp || !bottomUp) {
    feed({Event::Kind::CameraUnplugged,
          std::string(!topUp ? "top" : "bottom") + " camera is not attached", 1});
  } else {
    lockExposure();
  }
  notifier.ready(std::string("state ") + stateName(machine.state()));
  info("loop", "started: state " + std::string(stateName(machine.state())) + ", max skew " +
                   std::to_string(maxSkewNs / 1e6) + " ms");
}

// Both cameras get the same manual exposure, gain and white balance, on the capture worker so
// the loop does not wait for the readers.
void Daemon::Impl::lockExposure() {
  captureWorker.submit([this] {
    const drivers::CameraControls controls = lockedControls(config, topStream.controls());
    int64_t applied = 0;
    std::string error;
    const bool ok = topStream.applyControls(controls, 3000, applied, error) &&
                    bottomStream.applyControls(controls, 3000, applied, error);
    queue.post([this, ok, error] {
      exposureLocked = ok;
      if (ok) {
        info("capture", "exposure and white balance locked on both cameras");
      } else {
        warn("capture", "cannot lock exposure/white balance: " + error);
      }
    });
  });
}

// ---- the loop -----------------------------------------------------------------------------

std::vector<Action> Daemon::Impl::handle(const Event& event) {
  const State before = machine.state();
  auto actions = machine.handle(event);
  if (machine.state() != before) {
    info("state", std::string(stateName(before)) + " -> " + stateName(machine.state()) + " on " +
                      eventName(event.kind) + (event.detail.empty() ? "" : ": " + event.detail));
  }
  return actions;
}

void Daemon::Impl::feed(const Event& event) {
  for (const auto& action : handle(event)) act(action);
  updateOutputs();
}

void Daemon::Impl::act(const Action& action) {
  switch (action.kind) {
    case Action::Kind::StartCapture: {
      if (waiting.empty()) return;  // cannot happen: every accepted request is waiting
      Request request = waiting.front();
      waiting.pop_front();
      startCapture(request);
      return;
    }
    case Action::Kind::StartCalibrationShot: {
      if (waiting.empty()) return;
      Request request = waiting.front();
      waiting.pop_front();
      startCalibrationShot(request);
      return;
    }
    case Action::Kind::RunCalibration:
      runCalibration();
      return;
    case Action::Kind::Refuse: {
      ++refused;
      warn("loop", "request refused: " + action.detail);
      flash(refusedFlash());
      return;
    }
  }
}

void Daemon::Impl::updateOutputs() {
  const drivers::LedPattern wanted = ledPatternFor(machine.state());
  if (hw.led && flashUntilNs == 0 && (!ledShown || wanted != shownPattern)) {
    hw.led->setPattern(wanted);
    shownPattern = wanted;
    ledShown = true;
  }
  std::string text = std::string("state ") + stateName(machine.state());
  if (machine.fault() != Fault::None) text += " (" + machine.faultDetail() + ")";
  text += ", " + std::to_string(machine.pendingJobs()) + " pending, " + std::to_string(committed) +
          " stored";
  notifier.status(text);
}

void Daemon::Impl::flash(const drivers::LedPattern& pattern) {
  if (!hw.led) return;
  hw.led->setPattern(pattern);
  shownPattern = pattern;
  flashUntilNs = steadyNowNs() + 1000000000;
}

void Daemon::Impl::tick() {
  const int64_t now = steadyNowNs();
  if (flashUntilNs != 0 && now >= flashUntilNs) {
    flashUntilNs = 0;
    ledShown = false;
    updateOutputs();
  }
  // WATCHDOG=1 only while the loop turns (this tick) and the readers it depends on turn too.
  if (notifier.watchdogUsec() > 0 &&
      now - lastWatchdogNs >= static_cast<int64_t>(notifier.watchdogUsec()) * 1000 / 2) {
    const int64_t stale = 10000000000;
    const bool readersAlive =
        now - topStream.heartbeatNs() < stale && now - bottomStream.heartbeatNs() < stale &&
        (!buttonThread.joinable() || buttonDone || now - buttonHeartbeatNs.load() < stale);
    if (readersAlive) {
      notifier.watchdog();
      lastWatchdogNs = now;
    } else {
      warn("systemd", "a reader thread is stuck: not feeding the watchdog");
    }
  }
  if (machine.fault() == Fault::StorageFull && now - lastStorageCheckNs > 2000000000) {
    lastStorageCheckNs = now;
    try {
      locked.with([&](storage::CaptureStore& s) {
        s.requireSpace(captureBytesEstimate());
        return 0;
      });
      feed({Event::Kind::StorageOk, "", 1});
    } catch (const std::exception&) {
    }
  }
  if (options.exitWhenDone && hw.inputsDone && hw.inputsDone() && !machine.capturing() &&
      machine.queuedRequests() == 0 && machine.pendingJobs() == 0 && !machine.solving() &&
      waiting.empty() && !active) {
    // A replay whose presses left it in calibration mode can never leave it: say so and stop
    // rather than wait for a press that will not come.
    if (machine.calibrating()) {
      warn("loop", "replay finished in calibration mode (no finish press): stopping unsolved");
    } else {
      info("loop", "replay finished and the queue is empty: stopping");
    }
    stopping = true;
  }
}

static sigset_t stopSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  return signals;
}

int Daemon::Impl::loop() {
  const sigset_t signals = stopSignals();
  const int signalFd = ::signalfd(-1, &signals, SFD_CLOEXEC | SFD_NONBLOCK);
  const int timerFd = ::timerfd_create(CLOCK_MONOTONIC, TFD_CLOEXEC | TFD_NONBLOCK);
  if (signalFd < 0 || timerFd < 0) {
    startError = std::string("signalfd/timerfd: ") + std::strerror(errno);
    if (signalFd >= 0) ::close(signalFd);
    if (timerFd >= 0) ::close(timerFd);
    return 1;
  }
  itimerspec period{};
  period.it_interval.tv_sec = options.tickMs / 1000;
  period.it_interval.tv_nsec = (options.tickMs % 1000) * 1000000L;
  period.it_value = period.it_interval;
  ::timerfd_settime(timerFd, 0, &period, nullptr);

  const auto handler = [this](const nlohmann::json& request, ControlServer::ClientId id) {
    onControl(request, id);
  };
  while (!stopping) {
    std::vector<pollfd> fds = {
        {queue.fd(), POLLIN, 0}, {signalFd, POLLIN, 0}, {timerFd, POLLIN, 0}};
    control.addPollFds(fds);
    const int ready = ::poll(fds.data(), fds.size(), 1000);
    if (ready < 0) {
      if (errno == EINTR) continue;
      fail("loop", std::string("poll: ") + std::strerror(errno));
      break;
    }
    if (fds[1].revents & POLLIN) {
      signalfd_siginfo siginfo{};
      while (::read(signalFd, &siginfo, sizeof siginfo) == sizeof siginfo) {
        if (siginfo.ssi_signo == SIGHUP) {
          info("loop", "SIGHUP: configuration is read at start only; restart rigd to apply it");
        } else {
          info("loop", std::string("signal ") + strsignal(static_cast<int>(siginfo.ssi_signo)) +
                           ": stopping");
          stopping = true;
        }
      }
    }
    if (fds[2].revents & POLLIN) {
      uint64_t expirations = 0;
      [[maybe_unused]] const ssize_t got = ::read(timerFd, &expirations, sizeof expirations);
      tick();
    }
    if (fds[0].revents & POLLIN) queue.runPending();
    control.handle(fds, handler, steadyNowNs());
  }
  notifier.stopping();
  ::close(signalFd);
  ::close(timerFd);
  return 0;
}

// ---- handlers -----------------------------------------------------------------------------

void Daemon::Impl::buttonReader() {
  while (!stopping) {
    buttonHeartbeatNs = steadyNowNs();
    drivers::ButtonEvent event;
    const int status = hw.button->waitEvent(event, 100);
    if (status == 0) {
      queue.post([this, event] { onButton(event); });
    } else if (status == -ENODATA) {
      buttonDone = true;  // a replayed button with no events left
      return;
    } else if (status != -EAGAIN) {
      queue.post([status] {
        fail("button", drivers::errorText("button line failed (retrying in 1 s)", status));
      });
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }
}

void Daemon::Impl::onButton(const drivers::ButtonEvent& event) {
  using K = drivers::ButtonEvent::Kind;
  info("button", std::string(drivers::buttonEventName(event.kind)) + " at " +
                     std::to_string(event.timestampNs / 1000000) + " ms");
  switch (event.kind) {
    case K::Press:
      pressNs = event.timestampNs;
      longSeen = false;
      return;
    case K::LongPress:
      longSeen = true;
      accept({"button", event.timestampNs, std::nullopt}, Event::Kind::LongPress);
      return;
    case K::Release:
      // A short press is known only at its release; the pair is the first one after the press.
      if (pressNs && !longSeen) accept({"button", *pressNs, std::nullopt}, Event::Kind::Click);
      pressNs.reset();
      return;
  }
}

void Daemon::Impl::accept(Request request, Event::Kind kind) {
  const bool capture = kind == Event::Kind::Click || kind == Event::Kind::CaptureRequest;
  if (!capture) {
    const bool wasCalibrating = machine.calibrating();
    const bool wasQueued = machine.finishQueued();
    const auto actions = handle({kind, request.source, 1});
    std::string refusal;
    bool solving = false;
    for (const auto& a : actions) {
      if (a.kind == Action::Kind::Refuse) refusal = a.detail;
      if (a.kind == Action::Kind::RunCalibration) solving = true;
    }
    if (!wasQueued && machine.finishQueued()) {
      info("calibration", "finish kept: solving once the shot under way is done");
      solving = true;
    }
    if (!wasCalibrating && machine.calibrating()) {
      try {
        calibration.begin();
        calibration.setSerials(topStream.identity().serial, bottomStream.identity().serial);
      } catch (const std::exception& e) {
        fail("calibration", e.what());
      }
      info("calibration", "calibration mode: short presses capture checkerboard pairs into " +
                              calibration.folder() + ", a long press finishes");
    }
    if (request.client) {
      if (!refusal.empty()) {
        control.reply(*request.client, {{"ok", false}, {"error", refusal}});
      } else if (solving) {
        calibrationClient = request.client;  // answered when the solver is done
      } else {
        control.reply(*request.client, {{"ok", true}, {"state", stateName(machine.state())}});
      }
    }
    for (const auto& a : actions) act(a);
    updateOutputs();
    return;
  }
  waiting.push_back(request);
  const int queuedBefore = machine.queuedRequests();
  const auto actions = handle({kind, request.source, 1});
  const bool started = !actions.empty() && (actions[0].kind == Action::Kind::StartCapture ||
                                            actions[0].kind == Action::Kind::StartCalibrationShot);
  if (!started && machine.queuedRequests() == queuedBefore) {
    waiting.pop_back();  // refused
    const std::string why = actions.empty() ? "refused" : actions[0].detail;
    if (request.client) control.reply(*request.client, {{"ok", false}, {"error", why}});
  } else if (!started) {
    info("loop", "capture request queued behind the one under way");
  }
  for (const auto& a : actions) act(a);
  updateOutputs();
}

uint64_t Daemon::Impl::captureBytesEstimate() const {
  const auto mode = topStream.mode();
  const uint64_t frame = static_cast<uint64_t>(std::max(mode.width, 64)) *
                         static_cast<uint64_t>(std::max(mode.height, 32)) * 3;
  const uint64_t exposures = static_cast<uint64_t>(std::max(1, config.bracketing.exposures));
  const uint64_t results = static_cast<uint64_t>(config.processHeight) * 2 *
                           static_cast<uint64_t>(config.processHeight) * 4 * 3 * 12;
  return 2 * frame * (exposures + 1) + results;
}

void Daemon::Impl::startCapture(const Request& request) {
  active = request;
  PairSettings settings;
  settings.maxSkewNs = maxSkewNs;
  settings.retries = config.captureRetries;
  settings.bracketing = config.bracketing;
  const uint64_t estimate = captureBytesEstimate();
  captureWorker.submit([this, request, settings, estimate] {
    try {
      locked.with([&](storage::CaptureStore& s) {
        s.requireSpace(estimate);
        return 0;
      });
      CapturedPair pair = capturePair(topStream, bottomStream, request.atNs, settings);
      storage::RawCapture raw;
      raw.files["top.png"] = encodePng(pair.top, "top frame");
      raw.files["bottom.png"] = encodePng(pair.bottom, "bottom frame");
      for (size_t i = 0; i < pair.exposures.size(); ++i) {
        const std::string top = "top_e" + std::to_string(i) + ".png";
        const std::string bottom = "bottom_e" + std::to_string(i) + ".png";
        raw.files[top] = encodePng(pair.exposures[i].top, top);
        raw.files[bottom] = encodePng(pair.exposures[i].bottom, bottom);
        pair.metadata["exposures"][i]["top_file"] = top;
        pair.metadata["exposures"][i]["bottom_file"] = bottom;
      }
      pair.metadata["source"] = request.source;
      pair.metadata["format"] = "rig-raw-capture";
      pair.metadata["format_version"] = 1;
      raw.metadata = pair.metadata;
      const std::string name =
          locked.with([&](storage::CaptureStore& s) { return s.enqueueRaw(raw); });
      const nlohmann::json summary = {{"name", name},
                                      {"skew_ms", pair.metadata["skew_ms"]},
                                      {"attempts", pair.metadata["attempts"]}};
      queue.post([this, name, summary] { onCaptureDone(name, summary); });
    } catch (const storage::StorageFullError& e) {
      const std::string why = e.what();
      queue.post([this, why] { onCaptureFailed(why, true); });
    } catch (const std::exception& e) {
      const std::string why = e.what();
      queue.post([this, why] { onCaptureFailed(why, false); });
    }
  });
}

void Daemon::Impl::onCaptureDone(const std::string& name, const nlohmann::json& summary) {
  info("capture", name + ": raw pair stored (skew " + summary["skew_ms"].dump() + " ms), " +
                      "queued for processing");
  const std::optional<Request> done = active;
  active.reset();
  jobs.submit(name);
  if (done && done->client) {
    nlohmann::json answer = summary;
    answer["ok"] = true;
    control.reply(*done->client, answer);
  }
  feed({Event::Kind::CaptureDone, name, 1});
}

void Daemon::Impl::onCaptureFailed(const std::string& why, bool storageFull) {
  ++failedCaptures;
  lastError = why;
  fail("capture", why);
  const std::optional<Request> done = active;
  active.reset();
  if (done && done->client) control.reply(*done->client, {{"ok", false}, {"error", why}});
  if (storageFull) feed({Event::Kind::StorageFull, why, 1});
  // Requests queued behind this one are refused by the machine; answer them in order.
  const int queued = machine.queuedRequests();
  feed({Event::Kind::CaptureFailed, why, 1});
  for (int i = 0; i < queued && !waiting.empty(); ++i) {
    Request dropped = waiting.front();
    waiting.pop_front();
    if (dropped.client) {
      control.reply(*dropped.client,
                    {{"ok", false}, {"error", "the capture before failed: " + why}});
    }
  }
}

void Daemon::Impl::onJobDone(const JobOutcome& outcome) {
  if (outcome.committed) {
    ++committed;
    lastCapture = outcome.name;
  }
  if (outcome.processed) {
    ++processed;
    info("jobs", outcome.name + ": processed and stored in " + outcome.dir + " (" +
                     std::to_string(outcome.seconds) + " s)");
    feed({Event::Kind::JobDone, outcome.name, 1});
  } else {
    ++failedJobs;
    lastError = outcome.name + ": " + outcome.error;
    fail("jobs", lastError + (outcome.committed ? " (raw pair kept in " + outcome.dir + ")"
                                                : " (kept in the inbox for the next start)"));
    feed({Event::Kind::JobFailed, lastError, 1});
  }
}

void Daemon::Impl::onCameraBack() {
  if (!allCamerasStreaming()) return;
  feed({Event::Kind::CameraReplugged, "", 1});
  lockExposure();
}

void Daemon::Impl::startCalibrationShot(const Request& request) {
  active = request;
  PairSettings settings;
  settings.maxSkewNs = maxSkewNs;
  settings.retries = config.captureRetries;
  const BoardSpec board = parseBoard(config.calibrationBoard, config.calibrationSquareM);
  captureWorker.submit([this, request, settings, board] {
    try {
      const CapturedPair pair = capturePair(topStream, bottomStream, request.atNs, settings);
      const bool top = boardVisible(pair.top, board);
      const bool bottom = boardVisible(pair.bottom, board);
      const int shot = calibration.addShot(pair.top, pair.bottom);
      queue.post([this, shot, top, bottom] {
        info("calibration",
             "shot " + std::to_string(shot) + ": board " +
                 (top && bottom ? "found in both cameras"
                                : std::string("missing in ") + (!top && !bottom ? "both cameras"
                                                                : !top          ? "the top camera"
                                                                       : "the bottom camera")));
        const auto done = active;
        active.reset();
        if (done && done->client) {
          control.reply(
              *done->client,
              {{"ok", true}, {"shot", shot}, {"board_top", top}, {"board_bottom", bottom}});
        }
        feed({Event::Kind::CalibrationShotDone, "", 1});
        flash(top && bottom ? boardFoundFlash() : boardMissingFlash());
      });
    } catch (const std::exception& e) {
      const std::string why = e.what();
      queue.post([this, why] {
        fail("calibration", "shot failed: " + why);
        const auto done = active;
        active.reset();
        if (done && done->client) control.reply(*done->client, {{"ok", false}, {"error", why}});
        feed({Event::Kind::CalibrationShotFailed, why, 1});
        flash(refusedFlash());
      });
    }
  });
}

void Daemon::Impl::runCalibration() {
  const std::string target =
      config.calibration.empty() ? config.storage + "/rig.yaml" : config.calibration;
  const std::string rig = findRigBinary();
  captureWorker.submit([this, target, rig] {
    try {
      const std::string installed = calibration.solveAndInstall(rig, target, 900, &stopping);
      queue.post([this, installed] {
        info("calibration", "installed " + installed + " (previous kept as .previous)");
        if (calibrationClient) {
          control.reply(*calibrationClient, {{"ok", true}, {"installed", installed}});
        }
        calibrationClient.reset();
        feed({Event::Kind::CalibrationDone, installed, 1});
      });
    } catch (const std::exception& e) {
      const std::string why = e.what();
      if (stopping) {
        // The loop has ended and will not run the queue again: say it here.
        fail("calibration", why);
        return;
      }
      queue.post([this, why] {
        fail("calibration", why);
        if (calibrationClient) control.reply(*calibrationClient, {{"ok", false}, {"error", why}});
        calibrationClient.reset();
        feed({Event::Kind::CalibrationFailed, why, 1});
      });
    }
  });
}

nlohmann::json Daemon::Impl::statusJson() const {
  auto camera = [](const CameraStream& s) {
    const auto id = s.identity();
    return nlohmann::json{
        {"streaming", s.streaming()},   {"driver", id.driver},          {"name", id.name},
        {"serial", id.serial},          {"bus_path", id.busPath},       {"frames", s.framesSeen()},
        {"dropped", s.droppedFrames()}, {"corrupt", s.corruptFrames()}, {"unplugs", s.unplugs()}};
  };
  nlohmann::json j = {{"ok", true},
                      {"state", stateName(machine.state())},
                      {"fault", faultName(machine.fault())},
                      {"fault_detail", machine.faultDetail()},
                      {"pending_jobs", machine.pendingJobs()},
                      {"queued_requests", machine.queuedRequests()},
                      {"queue_limit", machine.queueLimit()},
                      {"capturing", machine.capturing()},
                      {"calibrating", machine.calibrating()},
                      {"calibration_shots", calibration.shots()},
                      {"calibration_finish_queued", machine.finishQueued()},
                      {"processing", jobs.current()},
                      {"stored", committed},
                      {"processed", processed},
                      {"failed_captures", failedCaptures},
                      {"failed_jobs", failedJobs},
                      {"refused", refused},
                      {"last_capture", lastCapture},
                      {"last_error", lastError},
                      {"max_skew_ms", maxSkewNs / 1e6},
                      {"exposure_locked", exposureLocked},
                      {"storage", config.storage},
                      {"cameras", {{"top", camera(topStream)}, {"bottom", camera(bottomStream)}}}};
  return j;
}

void Daemon::Impl::onControl(const nlohmann::json& request, ControlServer::ClientId id) {
  const std::string command = request["command"].get<std::string>();
  info("control", "rigctl " + command);
  const int64_t now = hw.clock ? hw.clock->nowNs() : drivers::monotonicNowNs();
  auto captureJson = [](const storage::CaptureInfo& c) {
    return nlohmann::json{
        {"name", c.name}, {"dir", c.dir}, {"files", c.fileCount}, {"bytes", c.totalBytes}};
  };
  try {
    if (command == "status") {
      control.reply(id, statusJson());
    } else if (command == "capture") {
      accept({"rigctl", now, id}, Event::Kind::CaptureRequest);
    } else if (command == "calibrate") {
      const bool finish = request.value("finish", false);
      accept({"rigctl", now, id},
             finish ? Event::Kind::CalibrateFinish : Event::Kind::CalibrateRequest);
    } else if (command == "list") {
      const auto all = locked.with([](storage::CaptureStore& s) { return s.list(); });
      nlohmann::json list = nlohmann::json::array();
      for (const auto& c : all) list.push_back(captureJson(c));
      control.reply(id, {{"ok", true}, {"captures", list}});
    } else if (command == "last") {
      const auto last = locked.with([](storage::CaptureStore& s) { return s.last(); });
      if (!last) {
        control.reply(id, {{"ok", false}, {"error", "no capture stored yet"}});
      } else {
        nlohmann::json answer = captureJson(*last);
        answer["ok"] = true;
        answer["manifest"] = last->manifest;
        control.reply(id, answer);
      }
    } else {
      control.reply(id, {{"ok", false},
                         {"error", "unknown command '" + command +
                                       "' (status, capture, calibrate, list, last)"}});
    }
  } catch (const std::exception& e) {
    control.reply(id, {{"ok", false}, {"error", e.what()}});
  }
}

// ---- Daemon -------------------------------------------------------------------------------

Daemon::Daemon(DaemonConfig config, Hardware hardware, DaemonOptions options) {
  if (!hardware.top || !hardware.bottom) throw rig::Error("rigd: both cameras are needed");
  impl_ = std::make_unique<Impl>(std::move(config), std::move(hardware), options);
}

Daemon::~Daemon() = default;

int Daemon::run() {
  Impl& d = *impl_;
  // Blocked before any thread starts, so every thread inherits the mask and the signals reach
  // only the loop's signalfd.
  const sigset_t signals = stopSignals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  int result = 0;
  try {
    d.startUp();
    result = d.loop();
  } catch (const std::exception& e) {
    startError_ = e.what();
    fail("loop", std::string("cannot start: ") + e.what());
    result = 1;
  }
  if (!d.startError.empty()) startError_ = d.startError;
  d.stopping = true;
  if (d.buttonThread.joinable()) d.buttonThread.join();
  d.captureWorker.stop();
  d.jobs.stop();
  d.topStream.stop();
  d.bottomStream.stop();
  d.control.close();
  if (d.hw.button) d.hw.button->close();
  if (d.hw.led) {
    d.hw.led->setPattern(drivers::LedPattern::off());
    d.hw.led->close();
  }
  info("loop", "stopped: " + std::to_string(d.committed) + " capture(s) stored this run");
  return result;
}

void Daemon::requestStop() {
  impl_->queue.post([this] { impl_->stopping = true; });
}

State Daemon::state() const {
  return impl_->machine.state();
}
nlohmann::json Daemon::status() const {
  return impl_->statusJson();
}
int Daemon::capturesCommitted() const {
  return impl_->committed;
}
int Daemon::capturesFailed() const {
  return impl_->failedCaptures;
}

}  // namespace rig::daemon
