// A camera that plays one camera of a recording, with its original timing or as fast as
// possible, and can drop frames, corrupt frames, and unplug and replug at a given frame. A
// manual exposure set during replay brightens or darkens the frames by its ratio to the
// recording's (in linear light, clipped), as the device would.
#pragma once

#include <deque>
#include <memory>
#include <set>
#include <string>

#include "drivers/camera.h"
#include "drivers/clock.h"
#include "drivers/recording/recording.h"

namespace rig::drivers {

enum class ReplayTiming { Original, AsFastAsPossible };

struct ReplayFaults {
  std::set<uint64_t> dropSequences;     // never delivered (a gap in the sequence numbers)
  std::set<uint64_t> corruptSequences;  // delivered damaged: nextFrame() returns -EBADMSG
  // The device disappears when this frame is due: nextFrame() returns -ENODEV, and open()
  // fails with -ENODEV until replugAfterNs have passed on the clock.
  std::optional<uint64_t> unplugAtSequence;
  int64_t replugAfterNs = 500000000;
  // Accepts manual exposures and reports them back but sends the picture unchanged, as some
  // UVC firmware does.
  bool ignoresExposure = false;
};

class ReplayCamera final : public Camera {
 public:
  // Frames keep their recorded timestamps (so the skew between the cameras is the recorded
  // one). With Original timing a frame is released when the clock has advanced by as much
  // since start() as the frame is after the recording's first frame (any camera), so cameras
  // replayed together stay in step.
  ReplayCamera(std::shared_ptr<const Recording> recording, std::string cameraId,
               ReplayTiming timing = ReplayTiming::AsFastAsPossible, ReplayFaults faults = {},
               Clock& clock = monotonicClock());

  int open() override;
  void close() override;
  CameraIdentity identity() const override;
  std::vector<CameraMode> modes() override;
  int configure(const CameraMode& mode) override;
  int start() override;
  int stop() override;
  int nextFrame(Frame& frame, int timeoutMs) override;
  int setControls(const CameraControls& controls) override;
  int getControls(CameraControls& controls) override;
  bool pollEvent(CameraEvent& event) override;

  // True once every frame has been played.
  bool finished() const { return next_ >= frames_.size(); }

 private:
  void pushEvent(CameraEvent::Kind kind, uint64_t count = 0);
  // The controls in force when the recording took a frame at monotonicNs.
  CameraControls recordedControlsAt(int64_t monotonicNs) const;

  std::shared_ptr<const Recording> recording_;
  std::string cameraId_;
  ReplayTiming timing_;
  ReplayFaults faults_;
  Clock& clock_;
  std::vector<RecordedFrame> frames_;
  CameraControls controls_;
  // The exposure in force before the last change, and the first frame index the change shows
  // in (the frame being exposed when it came keeps the old one).
  int exposureBefore_ = 0;
  size_t exposureFromFrame_ = 0;
  size_t next_ = 0;
  bool open_ = false;
  bool streaming_ = false;
  bool unplugged_ = false;
  bool unplugDone_ = false;
  bool resumeAfterUnplug_ = false;
  int64_t unpluggedAtNs_ = 0;
  int64_t startClockNs_ = 0;
  std::optional<uint64_t> lastSequence_;
  std::deque<CameraEvent> events_;
};

}  // namespace rig::drivers
