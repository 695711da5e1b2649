// Recording folders: index.json (nlohmann/json) plus one encoded file per frame.
#include "drivers/recording/recording.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/camera_json.h"

namespace rig::drivers {
namespace {

using nlohmann::json;

// Field readers that name what is wrong; they throw std::runtime_error, caught in
// loadRecording (no exception leaves this file).
struct FieldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const json& field(const json& object, const char* name, const std::string& where) {
  if (!object.is_object() || !object.contains(name)) {
    throw FieldError(where + ": missing \"" + name + "\"");
  }
  return object.at(name);
}

std::string textField(const json& object, const char* name, const std::string& where) {
  const json& value = field(object, name, where);
  if (!value.is_string()) throw FieldError(where + ": \"" + name + "\" is not a string");
  return value.get<std::string>();
}

int64_t integerField(const json& object, const char* name, const std::string& where) {
  const json& value = field(object, name, where);
  if (!value.is_number_integer()) throw FieldError(where + ": \"" + name + "\" is not an integer");
  return value.get<int64_t>();
}

CameraControls controlsFromJson(const json& j, const std::string& where) {
  CameraControls c;
  if (!j.is_object()) throw FieldError(where + ": controls are not an object");
  auto flag = [&](const char* name, std::optional<bool>& out) {
    if (!j.contains(name)) return;
    if (!j.at(name).is_boolean()) throw FieldError(where + ": \"" + name + "\" is not a boolean");
    out = j.at(name).get<bool>();
  };
  auto number = [&](const char* name, std::optional<int>& out) {
    if (j.contains(name)) out = static_cast<int>(integerField(j, name, where));
  };
  flag("auto_exposure", c.autoExposure);
  number("exposure_time_100us", c.exposureTime100us);
  number("gain", c.gain);
  flag("auto_white_balance", c.autoWhiteBalance);
  number("white_balance_kelvin", c.whiteBalanceKelvin);
  return c;
}

const char* buttonKindName(ButtonEvent::Kind kind) {
  return buttonEventName(kind);
}

ButtonEvent::Kind buttonKindFromName(const std::string& name, const std::string& where) {
  for (auto kind :
       {ButtonEvent::Kind::Press, ButtonEvent::Kind::Release, ButtonEvent::Kind::LongPress}) {
    if (name == buttonEventName(kind)) return kind;
  }
  throw FieldError(where + ": unknown button event \"" + name + "\"");
}

int writeFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes) {
  const std::string temp = path + ".tmp";
  FILE* file = std::fopen(temp.c_str(), "wb");
  if (!file) return -errno;
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  const int error = written ? 0 : -errno;
  if (std::fclose(file) != 0 || !written) {
    std::remove(temp.c_str());
    return error ? error : -EIO;
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int renameError = -errno;
    std::remove(temp.c_str());
    return renameError;
  }
  return 0;
}

int makeDirectory(const std::string& path) {
  if (::mkdir(path.c_str(), 0755) == 0 || errno == EEXIST) return 0;
  return -errno;
}

bool fileExists(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

std::string extensionFor(FrameEncoding encoding) {
  return encoding == FrameEncoding::Png ? ".png" : ".jpg";
}

}  // namespace

const RecordedCamera* Recording::camera(const std::string& id) const {
  for (const auto& camera : cameras) {
    if (camera.id == id) return &camera;
  }
  return nullptr;
}

std::vector<RecordedFrame> Recording::framesOf(const std::string& id) const {
  std::vector<RecordedFrame> result;
  std::copy_if(frames.begin(), frames.end(), std::back_inserter(result),
               [&](const RecordedFrame& f) { return f.camera == id; });
  return result;
}

int64_t Recording::startNs() const {
  if (frames.empty()) return 0;
  int64_t start = frames.front().monotonicNs;
  for (const auto& frame : frames) start = std::min(start, frame.monotonicNs);
  return start;
}

int loadRecording(const std::string& directory, Recording& recording, std::string& error) {
  const std::string indexPath = directory + "/index.json";
  std::ifstream in(indexPath, std::ios::binary);
  if (!in) {
    error = indexPath + ": cannot open (not a finished recording?)";
    return -ENOENT;
  }
  const json index = json::parse(in, nullptr, false);
  if (index.is_discarded()) {
    error = indexPath + ": not valid JSON";
    return -EINVAL;
  }
  Recording loaded;
  loaded.directory = directory;
  try {
    if (textField(index, "format", indexPath) != kRecordingFormat) {
      throw FieldError(indexPath + ": \"format\" is not \"" + kRecordingFormat + "\"");
    }
    loaded.version = static_cast<int>(integerField(index, "version", indexPath));
    if (loaded.version < 1 || loaded.version > kRecordingVersion) {
      throw FieldError(indexPath + ": version " + std::to_string(loaded.version) +
                       " is not supported (this build reads 1.." +
                       std::to_string(kRecordingVersion) + ")");
    }
    if (index.contains("created_by")) loaded.createdBy = textField(index, "created_by", indexPath);
    const json& cameras = field(index, "cameras", indexPath);
    if (!cameras.is_array() || cameras.empty()) {
      throw FieldError(indexPath + ": \"cameras\" is not a non-empty array");
    }
    for (size_t i = 0; i < cameras.size(); ++i) {
      const std::string where = indexPath + ": cameras[" + std::to_string(i) + "]";
      const json& c = cameras[i];
      RecordedCamera camera;
      camera.id = textField(c, "id", where);
      if (loaded.camera(camera.id)) throw FieldError(where + ": duplicate id " + camera.id);
      const json& identity = field(c, "identity", where);
      camera.identity.driver = textField(identity, "driver", where + ".identity");
      camera.identity.name = textField(identity, "name", where + ".identity");
      camera.identity.serial = textField(identity, "serial", where + ".identity");
      camera.identity.busPath = textField(identity, "bus_path", where + ".identity");
      const json& mode = field(c, "mode", where);
      camera.mode.width = static_cast<int>(integerField(mode, "width", where + ".mode"));
      camera.mode.height = static_cast<int>(integerField(mode, "height", where + ".mode"));
      const json& fps = field(mode, "fps", where + ".mode");
      if (!fps.is_number()) throw FieldError(where + ".mode: \"fps\" is not a number");
      camera.mode.fps = fps.get<double>();
      camera.mode.encoding = encodingFromName(textField(mode, "encoding", where + ".mode"));
      if (c.contains("controls")) camera.controls = controlsFromJson(c.at("controls"), where);
      loaded.cameras.push_back(camera);
    }
    const json& frames = field(index, "frames", indexPath);
    if (!frames.is_array()) throw FieldError(indexPath + ": \"frames\" is not an array");
    for (size_t i = 0; i < frames.size(); ++i) {
      const std::string where = indexPath + ": frames[" + std::to_string(i) + "]";
      const json& f = frames[i];
      RecordedFrame frame;
      frame.camera = textField(f, "camera", where);
      if (!loaded.camera(frame.camera)) {
        throw FieldError(where + ": unknown camera \"" + frame.camera + "\"");
      }
      const int64_t sequence = integerField(f, "sequence", where);
      if (sequence < 0) throw FieldError(where + ": negative sequence");
      frame.sequence = static_cast<uint64_t>(sequence);
      frame.monotonicNs = integerField(f, "monotonic_ns", where);
      if (f.contains("device_ns") && !f.at("device_ns").is_null()) {
        frame.deviceTimestampNs = integerField(f, "device_ns", where);
      }
      frame.file = textField(f, "file", where);
      if (frame.file.empty() || frame.file.front() == '/' ||
          frame.file.find("..") != std::string::npos) {
        throw FieldError(where + ": file \"" + frame.file + "\" is not inside the recording");
      }
      frame.encoding = encodingFromName(textField(f, "encoding", where));
      if (frame.encoding != FrameEncoding::Png && frame.encoding != FrameEncoding::Jpeg) {
        throw FieldError(where + ": encoding is not png or jpeg");
      }
      if (!fileExists(directory + "/" + frame.file)) {
        throw FieldError(where + ": frame file " + directory + "/" + frame.file + " is missing");
      }
      loaded.frames.push_back(frame);
    }
    std::stable_sort(loaded.frames.begin(), loaded.frames.end(),
                     [](const RecordedFrame& a, const RecordedFrame& b) {
                       return a.monotonicNs < b.monotonicNs;
                     });
    if (index.contains("control_changes")) {
      for (const json& c : index.at("control_changes")) {
        RecordedControlChange change;
        change.camera = textField(c, "camera", indexPath + ": control_changes");
        change.monotonicNs = integerField(c, "monotonic_ns", indexPath + ": control_changes");
        change.controls =
            controlsFromJson(field(c, "controls", indexPath), indexPath + ": control_changes");
        loaded.controlChanges.push_back(change);
      }
    }
    if (index.contains("button_events")) {
      for (const json& b : index.at("button_events")) {
        ButtonEvent event;
        event.kind = buttonKindFromName(textField(b, "kind", indexPath + ": button_events"),
                                        indexPath + ": button_events");
        event.timestampNs = integerField(b, "monotonic_ns", indexPath + ": button_events");
        loaded.buttonEvents.push_back(event);
      }
    }
  } catch (const std::exception& e) {
    error = e.what();
    return -EINVAL;
  }
  recording = std::move(loaded);
  return 0;
}

int readRecordedFrame(const Recording& recording, const RecordedFrame& frame,
                      std::vector<uint8_t>& bytes, std::string& error) {
  const std::string path = recording.directory + "/" + frame.file;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open frame";
    return -ENOENT;
  }
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return 0;
}

cv::Mat decodeImageBytes(const std::vector<uint8_t>& bytes) {
  if (bytes.empty()) return {};
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(
        cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<uint8_t*>(bytes.data())),
        cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    return {};
  }
  if (decoded.empty()) return {};
  cv::cvtColor(decoded, decoded, cv::COLOR_BGR2RGB);
  return decoded;
}

int RecordingWriter::create(const std::string& directory, std::string& error) {
  if (fileExists(directory + "/index.json")) {
    error = directory + ": already holds a recording (index.json); choose another folder";
    return -EEXIST;
  }
  for (const std::string& path : {directory, directory + "/frames"}) {
    if (int e = makeDirectory(path)) {
      error = path + ": cannot create folder";
      return e;
    }
  }
  recording_ = Recording{};
  recording_.directory = directory;
  return 0;
}

void RecordingWriter::addCamera(const RecordedCamera& camera) {
  recording_.cameras.push_back(camera);
}

int RecordingWriter::addFrame(const std::string& camera, const Frame& frame, std::string& error,
                              FrameEncoding encodeAs) {
  RecordedFrame recorded;
  recorded.camera = camera;
  recorded.sequence = frame.sequence;
  recorded.monotonicNs = frame.monotonicNs;
  recorded.deviceTimestampNs = frame.deviceTimestampNs;
  std::vector<uint8_t> bytes;
  if (!frame.encoded.empty() &&
      (frame.encoding == FrameEncoding::Png || frame.encoding == FrameEncoding::Jpeg ||
       frame.encoding == FrameEncoding::Mjpeg)) {
    bytes = frame.encoded;
    recorded.encoding =
        frame.encoding == FrameEncoding::Png ? FrameEncoding::Png : FrameEncoding::Jpeg;
  } else if (!frame.image.empty()) {
    recorded.encoding = encodeAs == FrameEncoding::Jpeg ? FrameEncoding::Jpeg : FrameEncoding::Png;
    bool encoded = false;
    try {
      cv::Mat bgr;
      cv::cvtColor(frame.image, bgr,
                   frame.image.channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_RGB2BGR);
      encoded = cv::imencode(extensionFor(recorded.encoding), bgr, bytes);
    } catch (const cv::Exception&) {
      encoded = false;  // an image type the codecs do not take; reported below
    }
    if (!encoded) {
      error = "cannot encode frame " + std::to_string(frame.sequence) + " of camera " + camera;
      return -EINVAL;
    }
  } else {
    error = "frame " + std::to_string(frame.sequence) + " of camera " + camera +
            " has neither an image nor PNG/JPEG bytes";
    return -EINVAL;
  }
  char name[96];
  std::snprintf(name, sizeof name, "frames/%s_%08llu", camera.c_str(),
                static_cast<unsigned long long>(frame.sequence));
  recorded.file = std::string(name) + extensionFor(recorded.encoding);
  const std::string path = recording_.directory + "/" + recorded.file;
  if (int e = writeFileAtomically(path, bytes)) {
    error = path + ": cannot write frame";
    return e;
  }
  recording_.frames.push_back(recorded);
  return 0;
}

void RecordingWriter::addControlChange(const RecordedControlChange& change) {
  recording_.controlChanges.push_back(change);
}

void RecordingWriter::addButtonEvent(const ButtonEvent& event) {
  recording_.buttonEvents.push_back(event);
}

int RecordingWriter::finish(const std::string& createdBy, std::string& error) {
  recording_.createdBy = createdBy;
  json index;
  index["format"] = kRecordingFormat;
  index["version"] = kRecordingVersion;
  index["created_by"] = createdBy;
  json cameras = json::array();
  for (const auto& camera : recording_.cameras) {
    cameras.push_back({{"id", camera.id},
                       {"identity",
                        {{"driver", camera.identity.driver},
                         {"name", camera.identity.name},
                         {"serial", camera.identity.serial},
                         {"bus_path", camera.identity.busPath}}},
                       {"mode",
                        {{"width", camera.mode.width},
                         {"height", camera.mode.height},
                         {"fps", camera.mode.fps},
                         {"encoding", encodingName(camera.mode.encoding)}}},
                       {"controls", cameraControlsJson(camera.controls)}});
  }
  index["cameras"] = cameras;
  std::vector<RecordedFrame> frames = recording_.frames;
  std::stable_sort(
      frames.begin(), frames.end(),
      [](const RecordedFrame& a, const RecordedFrame& b) { return a.monotonicNs < b.monotonicNs; });
  json frameList = json::array();
  for (const auto& frame : frames) {
    json f = {{"camera", frame.camera},
              {"sequence", frame.sequence},
              {"monotonic_ns", frame.monotonicNs},
              {"file", frame.file},
              {"encoding", encodingName(frame.encoding)}};
    f["device_ns"] = frame.deviceTimestampNs ? json(*frame.deviceTimestampNs) : json(nullptr);
    frameList.push_back(f);
  }
  index["frames"] = frameList;
  json changes = json::array();
  for (const auto& change : recording_.controlChanges) {
    changes.push_back({{"camera", change.camera},
                       {"monotonic_ns", change.monotonicNs},
                       {"controls", cameraControlsJson(change.controls)}});
  }
  index["control_changes"] = changes;
  json buttons = json::array();
  for (const auto& event : recording_.buttonEvents) {
    buttons.push_back({{"kind", buttonKindName(event.kind)}, {"monotonic_ns", event.timestampNs}});
  }
  index["button_events"] = buttons;
  const std::string text = index.dump(1) + "\n";
  const std::string path = recording_.directory + "/index.json";
  if (int e = writeFileAtomically(path, std::vector<uint8_t>(text.begin(), text.end()))) {
    error = path + ": cannot write the index";
    return e;
  }
  return 0;
}

}  // namespace rig::drivers
