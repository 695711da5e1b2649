// Gear360Camera: the mode switch, the command channel and the stream, with every unexpected
// answer logged with what was being done.
#include "drivers/gear360/gear360_camera.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>

#include "drivers/gear360/protocol.h"
#include "drivers/log.h"

namespace rig::drivers {
namespace {

std::string hexDump(const uint8_t* data, size_t size) {
  std::string text;
  char byte[4];
  for (size_t i = 0; i < std::min<size_t>(size, 16); ++i) {
    std::snprintf(byte, sizeof byte, "%02x ", data[i]);
    text += byte;
  }
  if (size > 16) text += "...";
  return text;
}

std::string hex16(uint16_t value) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%04x", value);
  return text;
}

constexpr size_t kStreamReadSize = 256 * 1024;

}  // namespace

Gear360Camera::Gear360Camera(UsbBus& bus, Gear360Config config,
                             std::unique_ptr<VideoDecoder> decoder, Clock& clock)
    : bus_(bus), config_(std::move(config)), decoder_(std::move(decoder)), clock_(clock) {}

Gear360Camera::~Gear360Camera() {
  close();
}

void Gear360Camera::pushEvent(CameraEvent::Kind kind) {
  events_.push_back({kind, clock_.nowNs(), 0});
}

int Gear360Camera::lost(int error, const std::string& what) {
  if (error != -ENODEV) return error;
  if (!lost_) {
    logError(errorText("gear360 " + device_.identityText() + ": " + what + ", device gone", error));
    pushEvent(CameraEvent::Kind::Unplugged);
  }
  lost_ = true;
  streaming_ = false;
  transport_.reset();
  return -ENODEV;
}

int Gear360Camera::findDevice(UsbDeviceInfo& found) {
  for (const UsbDeviceInfo& info : bus_.devices(gear360::kVendorId, 0)) {
    if (info.productId != gear360::kMtpProductId && info.productId != gear360::kVr360ProductId) {
      continue;
    }
    if (!config_.portPath.empty() && info.portPath != config_.portPath) continue;
    if (!config_.serial.empty() && info.serial != config_.serial) continue;
    found = info;
    return 0;
  }
  return -ENODEV;
}

int Gear360Camera::switchToVr360(const UsbDeviceInfo& device) {
  int error = 0;
  auto mtp = bus_.openDevice(device.portPath, gear360::kInterface, error);
  if (!mtp) {
    logError(errorText("gear360 " + device.identityText() + ": cannot open in MTP mode", error));
    return error;
  }
  const auto steps = gear360::modeSwitchSequence();
  std::vector<uint8_t> buffer(4096);
  for (size_t s = 0; s < steps.size(); ++s) {
    const auto& step = steps[s];
    // The camera may re-enumerate as soon as GetObjectInfo has been answered.
    const bool mayBeGone = s + 1 == steps.size();
    const auto command =
        gear360::encodePtpCommand(step.operation, step.transactionId, step.parameters);
    int n = mtp->bulkWrite(gear360::kMtpOut, command.data(), int(command.size()),
                           config_.commandTimeoutMs);
    if (n < 0 && mayBeGone) return 0;
    if (n < 0) {
      logError(errorText(std::string("gear360 mode switch: sending ") + step.name, n));
      return n;
    }
    for (;;) {
      n = mtp->bulkRead(gear360::kMtpIn, buffer.data(), int(buffer.size()),
                        config_.commandTimeoutMs);
      if (n < 0 && mayBeGone) return 0;
      if (n < 0) {
        logError(errorText(std::string("gear360 mode switch: no answer to ") + step.name, n));
        return n;
      }
      gear360::PtpContainer container;
      if (gear360::decodePtpContainer(buffer.data(), size_t(n), container) != 0) {
        logError(std::string("gear360 mode switch: malformed answer to ") + step.name + ": " +
                 hexDump(buffer.data(), size_t(n)));
        return -EPROTO;
      }
      if (container.transactionId != step.transactionId) {
        logError(std::string("gear360 mode switch: answer to ") + step.name +
                 " has transaction id " + std::to_string(container.transactionId) + ", expected " +
                 std::to_string(step.transactionId));
        return -EPROTO;
      }
      if (container.type == gear360::kPtpData) continue;  // the response follows
      if (container.type != gear360::kPtpResponse) {
        logError(std::string("gear360 mode switch: unexpected container type ") +
                 std::to_string(container.type) + " answering " + step.name);
        return -EPROTO;
      }
      // The first CloseSession is sent without a session; "session not open" is fine there.
      const bool ok = container.code == gear360::kPtpResponseOk ||
                      (s == 0 && container.code == gear360::kPtpSessionNotOpen);
      if (!ok) {
        logError(std::string("gear360 mode switch: ") + step.name + " answered " +
                 hex16(container.code));
        return -EPROTO;
      }
      break;
    }
  }
  return 0;
}

int Gear360Camera::waitForVr360(const std::string& portPath) {
  const int64_t deadline = clock_.nowNs() + int64_t{config_.modeSwitchTimeoutMs} * 1000000;
  for (;;) {
    for (const UsbDeviceInfo& info : bus_.devices(gear360::kVendorId, gear360::kVr360ProductId)) {
      if (info.portPath == portPath) {
        device_ = info;
        return 0;
      }
    }
    if (clock_.nowNs() >= deadline) {
      logError("gear360 at " + portPath + ": did not come back as 04e8:a50c within " +
               std::to_string(config_.modeSwitchTimeoutMs) + " ms after the mode switch");
      return -ETIMEDOUT;
    }
    clock_.sleepUntilNs(std::min(deadline, clock_.nowNs() + 50000000));
  }
}

int Gear360Camera::open() {
  if (transport_) return 0;
  UsbDeviceInfo device;
  if (int e = findDevice(device)) return e;
  device_ = device;
  if (device.productId == gear360::kMtpProductId) {
    if (int e = switchToVr360(device)) return e;
    if (int e = waitForVr360(device.portPath)) return e;
  }
  int error = 0;
  transport_ = bus_.openDevice(device_.portPath, gear360::kInterface, error);
  if (!transport_) {
    logError(errorText("gear360 " + device_.identityText() + ": cannot open the VR360 interface",
                       error));
    return error;
  }
  if (lost_ && everOpened_) pushEvent(CameraEvent::Kind::Replugged);
  lost_ = false;
  everOpened_ = true;
  demuxer_.reset();
  pending_.clear();
  decoded_.clear();
  return 0;
}

void Gear360Camera::close() {
  streaming_ = false;
  transport_.reset();
}

CameraIdentity Gear360Camera::identity() const {
  CameraIdentity identity;
  identity.driver = "gear360";
  identity.name = device_.product.empty() ? "Gear 360 (SM-R210)" : device_.product;
  identity.serial = device_.serial;
  identity.busPath = device_.portPath;
  identity.node = "usb:" + device_.portPath;
  return identity;
}

std::vector<CameraMode> Gear360Camera::modes() {
  std::vector<CameraMode> modes;
  for (const auto& profile : gear360::streamProfiles()) {
    modes.push_back({FrameEncoding::Hevc, profile.width, profile.height, profile.fps});
  }
  return modes;
}

int Gear360Camera::command(const std::string& text, std::string& reply) {
  if (!transport_) return lost_ ? -ENODEV : -EBADF;
  const auto frame = gear360::frameCommand(text);
  if (frame.empty()) {
    logError("gear360: not a valid command: \"" + text + "\"");
    return -EINVAL;
  }
  int n = transport_->bulkWrite(gear360::kCommandOut, frame.data(), int(frame.size()),
                                config_.commandTimeoutMs);
  if (n < 0) {
    if (n != -ENODEV) logError(errorText("gear360: sending \"" + text + "\"", n));
    return lost(n, "sending \"" + text + "\"");
  }
  std::vector<uint8_t> buffer(1024);
  n = transport_->bulkRead(gear360::kReplyIn, buffer.data(), int(buffer.size()),
                           config_.commandTimeoutMs);
  if (n == -ETIMEDOUT) {
    logError("gear360: no reply to \"" + text + "\" within " +
             std::to_string(config_.commandTimeoutMs) + " ms");
    return n;
  }
  if (n < 0) {
    if (n != -ENODEV) logError(errorText("gear360: reading the reply to \"" + text + "\"", n));
    return lost(n, "reading the reply to \"" + text + "\"");
  }
  if (gear360::parseReply(buffer.data(), size_t(n), reply) != 0) {
    logError("gear360: malformed reply to \"" + text + "\": " + hexDump(buffer.data(), size_t(n)));
    return -EPROTO;
  }
  logInfo("gear360: \"" + text + "\" -> \"" + reply + "\"");
  return 0;
}

int Gear360Camera::configure(const CameraMode& mode) {
  if (!transport_) return lost_ ? -ENODEV : -EBADF;
  for (const auto& profile : gear360::streamProfiles()) {
    if (profile.width != mode.width || profile.height != mode.height) continue;
    if (mode.fps > 0 && profile.fps != mode.fps) continue;
    std::string reply;
    if (int e = command(gear360::streamQualityCommand(profile.profile), reply)) return e;
    return command(gear360::lensModeCommand(config_.lensMode), reply);
  }
  return -EINVAL;
}

int Gear360Camera::start() {
  if (!transport_) return lost_ ? -ENODEV : -EBADF;
  if (streaming_) return 0;
  std::string reply;
  if (int e = command(gear360::kStreamStartCommand, reply)) return e;
  demuxer_.reset();
  streaming_ = true;
  return 0;
}

int Gear360Camera::stop() {
  streaming_ = false;
  return 0;
}

int Gear360Camera::nextFrame(Frame& frame, int timeoutMs) {
  if (lost_) return -ENODEV;
  if (!transport_ || !streaming_) return -EBADF;
  const int64_t deadline = clock_.nowNs() + int64_t{std::max(timeoutMs, 0)} * 1000000;
  readBuffer_.resize(kStreamReadSize);
  for (;;) {
    if (!decoded_.empty()) {
      frame = std::move(decoded_.front());
      decoded_.pop_front();
      return 0;
    }
    while (!pending_.empty()) {
      StreamChunk chunk = std::move(pending_.front());
      pending_.pop_front();
      if (chunk.kind != StreamChunk::Kind::Video) continue;  // audio is not used
      Frame out;
      out.encoding = FrameEncoding::Hevc;
      out.monotonicNs = clock_.nowNs();
      if (chunk.prefix) out.deviceTimestampNs = int64_t(*chunk.prefix) * config_.prefixUnitNs;
      out.sequence = sequence_++;
      if (!decoder_) {
        out.encoded = std::move(chunk.data);
        frame = std::move(out);
        return 0;
      }
      std::vector<cv::Mat> pictures;
      const int status = decoder_->decode(chunk.data.data(), chunk.data.size(), pictures);
      if (status < 0) {
        pushEvent(CameraEvent::Kind::CorruptFrame);
        return -EBADMSG;
      }
      // A decoder with delay hands pictures out later; each becomes one frame.
      for (auto& picture : pictures) {
        Frame decoded = out;
        decoded.image = picture;
        decoded_.push_back(std::move(decoded));
      }
      if (!decoded_.empty()) {
        decoded_.back().encoded = std::move(chunk.data);
        break;
      }
    }
    if (!decoded_.empty()) continue;
    const int64_t left = deadline - clock_.nowNs();
    if (left <= 0) return -EAGAIN;
    const int n = transport_->bulkRead(gear360::kStreamIn, readBuffer_.data(),
                                       int(readBuffer_.size()), int((left + 999999) / 1000000));
    if (n == -ETIMEDOUT) return -EAGAIN;
    if (n < 0) {
      if (n != -ENODEV) logError(errorText("gear360: reading the stream", n));
      return lost(n, "reading the stream");
    }
    std::vector<StreamChunk> chunks;
    demuxer_.feed(readBuffer_.data(), size_t(n), chunks);
    for (auto& chunk : chunks) pending_.push_back(std::move(chunk));
  }
}

int Gear360Camera::setControls(const CameraControls&) {
  return -EINVAL;
}

int Gear360Camera::getControls(CameraControls& controls) {
  controls = CameraControls{};
  return 0;
}

bool Gear360Camera::pollEvent(CameraEvent& event) {
  if (events_.empty()) return false;
  event = events_.front();
  events_.pop_front();
  return true;
}

}  // namespace rig::drivers
