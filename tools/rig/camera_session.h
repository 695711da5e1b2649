// What `rig record`, `rig replay` and `rig capture` share: opening cameras (recorded or live),
// streaming from both at once, and turning driver errors into one clear rig::Error.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "drivers/camera.h"
#include "drivers/fake/replay_camera.h"
#include "drivers/recording/recording.h"

namespace rig::cli {

// Loads a recording; throws rig::Error naming the folder and the field at fault.
std::shared_ptr<drivers::Recording> loadRecordingOrThrow(const std::string& directory);

// A live camera, not opened yet, from a selector (drivers/camera_selector.h): /dev/videoN,
// v4l2:serial=S, v4l2:bus=B, gear360, gear360:serial=S, gear360:port=P. Throws UsageError for
// a bad selector, rig::Error when no V4L2 camera has the identity asked for.
std::unique_ptr<drivers::Camera> makeLiveCamera(const std::string& spec);

// Opens, configures (the first mode, or the one of `width` x `height` when given) and starts;
// returns the mode; throws rig::Error naming the camera.
drivers::CameraMode startCamera(drivers::Camera& camera, const std::string& role, int width = 0,
                                int height = 0);

// What one camera delivered while streaming.
struct StreamLog {
  std::string role;
  std::vector<drivers::Frame> frames;  // delivered frames (images kept only if asked)
  int corrupt = 0;
  int unplugs = 0;
  int recoveries = 0;
  int64_t dropped = 0;  // sequence-number gaps
  std::vector<drivers::CameraEvent> events;
  std::string failure;  // why it stopped early, empty if it did not
};

struct StreamSettings {
  int maxFrames = 0;               // stop after this many frames (0: no limit)
  int64_t durationNs = 0;          // stop after this long (0: no limit)
  int64_t idleStopNs = 0;          // stop when no frame came for this long (0: never)
  int64_t recoverNs = 3000000000;  // how long to keep reopening an unplugged camera
  bool keepImages = true;
  // Stops camera i early once this says so (a replay that has played every frame).
  std::function<bool(size_t)> finished;
  // The mode camera i is brought back in after an unplug (default: its first mode).
  std::vector<drivers::CameraMode> modes;
};

// Streams every camera on its own thread until its limit; unplugs are handled by closing and
// reopening until recoverNs runs out. One log per camera, in the order given.
std::vector<StreamLog> streamCameras(const std::vector<drivers::Camera*>& cameras,
                                     const std::vector<std::string>& roles,
                                     const StreamSettings& settings);

// "1,5,7" -> {1, 5, 7}; throws UsageError naming the option.
std::set<uint64_t> parseSequenceList(const std::string& text, const std::string& option);

}  // namespace rig::cli
