// ReplayCamera: recorded frames played back through the Camera interface, with faults.
#include "drivers/fake/replay_camera.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/log.h"

namespace rig::drivers {

namespace {

// The manual exposure (100 us units) a control set asks for; 0 = automatic or unknown.
int manualExposure(const CameraControls& controls) {
  if (controls.autoExposure.value_or(true) || !controls.exposureTime100us) return 0;
  return std::max(*controls.exposureTime100us, 0);
}

// The frame as the camera would have taken it with `gain` times the light: in linear light
// (the sRGB curve; the device's own curve is not known), clipped where the sensor saturates.
// The curve is written out here rather than taken from pipeline/core so the drivers stay free
// of the pipeline.
cv::Mat exposeBy(const cv::Mat& rgb, double gain) {
  cv::Mat table(1, 256, CV_8U);
  for (int i = 0; i < 256; ++i) {
    const double c = i / 255.0;
    const double linear = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    const double exposed = std::min(1.0, gain * linear);
    const double encoded =
        exposed <= 0.0031308 ? 12.92 * exposed : 1.055 * std::pow(exposed, 1 / 2.4) - 0.055;
    table.at<uint8_t>(i) = static_cast<uint8_t>(std::lround(encoded * 255.0));
  }
  cv::Mat out;
  cv::LUT(rgb, table, out);
  return out;
}

}  // namespace

ReplayCamera::ReplayCamera(std::shared_ptr<const Recording> recording, std::string cameraId,
                           ReplayTiming timing, ReplayFaults faults, Clock& clock)
    : recording_(std::move(recording)),
      cameraId_(std::move(cameraId)),
      timing_(timing),
      faults_(std::move(faults)),
      clock_(clock) {}

void ReplayCamera::pushEvent(CameraEvent::Kind kind, uint64_t count) {
  events_.push_back({kind, clock_.nowNs(), count});
}

int ReplayCamera::open() {
  if (open_) return 0;
  if (unplugged_) {
    if (clock_.nowNs() < unpluggedAtNs_ + faults_.replugAfterNs) return -ENODEV;
    unplugged_ = false;
    pushEvent(CameraEvent::Kind::Replugged);
    // A replugged camera comes back with its power-on settings, not the ones set before.
    if (const RecordedCamera* camera = recording_->camera(cameraId_)) controls_ = camera->controls;
  }
  const RecordedCamera* camera = recording_->camera(cameraId_);
  if (!camera) {
    logError("replay: recording " + recording_->directory + " has no camera \"" + cameraId_ + "\"");
    return -ENOENT;
  }
  if (frames_.empty() && next_ == 0) {
    frames_ = recording_->framesOf(cameraId_);
    controls_ = camera->controls;
  }
  open_ = true;
  return 0;
}

void ReplayCamera::close() {
  streaming_ = false;
  open_ = false;
}

CameraIdentity ReplayCamera::identity() const {
  CameraIdentity identity;
  if (const RecordedCamera* camera = recording_->camera(cameraId_)) identity = camera->identity;
  identity.node = recording_->directory + "#" + cameraId_;
  return identity;
}

std::vector<CameraMode> ReplayCamera::modes() {
  const RecordedCamera* camera = recording_->camera(cameraId_);
  if (!camera) return {};
  return {camera->mode};
}

int ReplayCamera::configure(const CameraMode& mode) {
  if (!open_) return unplugged_ ? -ENODEV : -EBADF;
  const RecordedCamera* camera = recording_->camera(cameraId_);
  if (mode.width != camera->mode.width || mode.height != camera->mode.height) return -EINVAL;
  return 0;
}

int ReplayCamera::start() {
  if (!open_) return unplugged_ ? -ENODEV : -EBADF;
  streaming_ = true;
  // Original timing: the clock now stands for the recording's first instant. After a replug
  // it stands for the next frame's instant instead (what happened meanwhile is lost below).
  const int64_t recordingStart = recording_->startNs();
  if (next_ == 0 || next_ >= frames_.size()) {
    startClockNs_ = clock_.nowNs();
  } else if (resumeAfterUnplug_) {
    resumeAfterUnplug_ = false;
    // Frames due while the camera was away are gone, as on a real device.
    const int64_t away = clock_.nowNs() - unpluggedAtNs_;
    const int64_t resumeAt = frames_[next_ - 1].monotonicNs + away;
    while (next_ < frames_.size() && frames_[next_].monotonicNs < resumeAt) ++next_;
    startClockNs_ = clock_.nowNs() - (resumeAt - recordingStart);
  }
  return 0;
}

int ReplayCamera::stop() {
  streaming_ = false;
  return 0;
}

int ReplayCamera::nextFrame(Frame& frame, int timeoutMs) {
  if (unplugged_) return -ENODEV;
  if (!open_ || !streaming_) return -EBADF;
  const int64_t deadline = clock_.nowNs() + int64_t{std::max(timeoutMs, 0)} * 1000000;
  while (next_ < frames_.size() && faults_.dropSequences.count(frames_[next_].sequence)) ++next_;
  if (next_ >= frames_.size()) {
    // The recording is over: like a camera that stopped sending.
    clock_.sleepUntilNs(deadline);
    return -EAGAIN;
  }
  const RecordedFrame& recorded = frames_[next_];
  if (timing_ == ReplayTiming::Original) {
    const int64_t due = startClockNs_ + (recorded.monotonicNs - recording_->startNs());
    if (due > deadline) {
      clock_.sleepUntilNs(deadline);
      return -EAGAIN;
    }
    clock_.sleepUntilNs(due);
  }
  if (faults_.unplugAtSequence && *faults_.unplugAtSequence == recorded.sequence && !unplugDone_) {
    unplugDone_ = true;
    resumeAfterUnplug_ = true;
    unplugged_ = true;
    open_ = false;
    streaming_ = false;
    unpluggedAtNs_ = clock_.nowNs();
    ++next_;
    pushEvent(CameraEvent::Kind::Unplugged);
    return -ENODEV;
  }
  ++next_;
  if (lastSequence_ && recorded.sequence > *lastSequence_ + 1) {
    pushEvent(CameraEvent::Kind::FramesDropped, recorded.sequence - *lastSequence_ - 1);
  }
  lastSequence_ = recorded.sequence;

  std::string error;
  std::vector<uint8_t> bytes;
  if (int e = readRecordedFrame(*recording_, recorded, bytes, error)) {
    logError("replay: " + error);
    return e;
  }
  if (faults_.corruptSequences.count(recorded.sequence)) {
    // A transfer cut short, as a real camera delivers now and then.
    bytes.resize(bytes.size() / 3);
    for (size_t i = 0; i < bytes.size(); i += 7) bytes[i] ^= 0x5A;
  }
  frame = Frame{};
  frame.image = decodeImageBytes(bytes);
  // A manual exposure other than the recording's changes the picture as it would on the
  // device (bracketing replays this way), so the bytes are encoded again from the result.
  const int recordedExposure = manualExposure(recordedControlsAt(recorded.monotonicNs));
  // The frame handed out next was already being exposed when the control changed: like a UVC
  // camera, the new exposure shows from the frame after it.
  const int exposure = next_ - 1 < exposureFromFrame_ ? exposureBefore_ : manualExposure(controls_);
  if (!faults_.ignoresExposure && !frame.image.empty() && recordedExposure > 0 && exposure > 0 &&
      exposure != recordedExposure) {
    frame.image = exposeBy(frame.image, static_cast<double>(exposure) / recordedExposure);
    cv::Mat bgr;
    cv::cvtColor(frame.image, bgr, cv::COLOR_RGB2BGR);
    bytes.clear();
    cv::imencode(recorded.encoding == FrameEncoding::Png ? ".png" : ".jpg", bgr, bytes);
  }
  frame.encoded = std::move(bytes);
  frame.encoding = recorded.encoding;
  frame.monotonicNs = recorded.monotonicNs;
  frame.deviceTimestampNs = recorded.deviceTimestampNs;
  frame.sequence = recorded.sequence;
  if (frame.image.empty()) {
    pushEvent(CameraEvent::Kind::CorruptFrame);
    return -EBADMSG;
  }
  return 0;
}

CameraControls ReplayCamera::recordedControlsAt(int64_t monotonicNs) const {
  CameraControls controls;
  if (const RecordedCamera* camera = recording_->camera(cameraId_)) controls = camera->controls;
  for (const RecordedControlChange& change : recording_->controlChanges) {
    if (change.camera == cameraId_ && change.monotonicNs <= monotonicNs) {
      applyControlChanges(controls, change.controls);
    }
  }
  return controls;
}

int ReplayCamera::setControls(const CameraControls& controls) {
  if (!open_) return unplugged_ ? -ENODEV : -EBADF;
  const int exposureBefore = manualExposure(controls_);
  applyControlChanges(controls_, controls);
  if (manualExposure(controls_) != exposureBefore) {
    exposureBefore_ = exposureBefore;
    exposureFromFrame_ = next_ + 1;
  }
  return 0;
}

int ReplayCamera::getControls(CameraControls& controls) {
  if (!open_) return unplugged_ ? -ENODEV : -EBADF;
  controls = controls_;
  return 0;
}

bool ReplayCamera::pollEvent(CameraEvent& event) {
  if (events_.empty()) return false;
  event = events_.front();
  events_.pop_front();
  return true;
}

}  // namespace rig::drivers
