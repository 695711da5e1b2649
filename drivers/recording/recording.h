// The on-disk recording of a capture session (format in drivers/RECORDING.md): reading and
// writing the index and the encoded frames.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/button.h"
#include "drivers/camera.h"
#include "drivers/frame.h"

namespace rig::drivers {

constexpr int kRecordingVersion = 1;
constexpr const char* kRecordingFormat = "rig-recording";

struct RecordedCamera {
  std::string id;  // the role in the rig: "top", "bottom"
  CameraIdentity identity;
  CameraMode mode;
  CameraControls controls;  // as set when recording started
};

struct RecordedFrame {
  std::string camera;
  uint64_t sequence = 0;
  int64_t monotonicNs = 0;
  std::optional<int64_t> deviceTimestampNs;
  std::string file;  // relative to the recording folder
  FrameEncoding encoding = FrameEncoding::Png;
};

struct RecordedControlChange {
  std::string camera;
  int64_t monotonicNs = 0;
  CameraControls controls;
};

struct Recording {
  std::string directory;
  int version = kRecordingVersion;
  std::string createdBy;
  std::vector<RecordedCamera> cameras;
  std::vector<RecordedFrame> frames;  // all cameras, in time order
  std::vector<RecordedControlChange> controlChanges;
  std::vector<ButtonEvent> buttonEvents;

  const RecordedCamera* camera(const std::string& id) const;
  std::vector<RecordedFrame> framesOf(const std::string& id) const;
  // The earliest frame timestamp of any camera (0 when there are no frames).
  int64_t startNs() const;
};

// Loads REC/index.json and checks it: format, version, every camera and frame field, frame
// files present. Returns 0, or -errno with `error` naming the file and the field at fault.
int loadRecording(const std::string& directory, Recording& recording, std::string& error);

// Reads one frame's encoded bytes.
int readRecordedFrame(const Recording& recording, const RecordedFrame& frame,
                      std::vector<uint8_t>& bytes, std::string& error);

// Decodes PNG / JPEG bytes to RGB; empty Mat when they are not a valid image.
cv::Mat decodeImageBytes(const std::vector<uint8_t>& bytes);

// Writes a recording: frames as they come (each file written whole under a temporary name and
// renamed), the index last, so a folder without index.json is an unfinished recording.
class RecordingWriter {
 public:
  // Creates DIR and DIR/frames; refuses a folder that already holds a recording.
  int create(const std::string& directory, std::string& error);
  void addCamera(const RecordedCamera& camera);
  // Stores the frame's bytes as they are when they are PNG/JPEG/MJPEG, else encodes its image
  // with `encodeAs` (Png or Jpeg).
  int addFrame(const std::string& camera, const Frame& frame, std::string& error,
               FrameEncoding encodeAs = FrameEncoding::Png);
  void addControlChange(const RecordedControlChange& change);
  void addButtonEvent(const ButtonEvent& event);
  // Writes index.json.
  int finish(const std::string& createdBy, std::string& error);

  const Recording& recording() const { return recording_; }

 private:
  Recording recording_;
};

}  // namespace rig::drivers
