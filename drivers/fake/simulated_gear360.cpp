// The simulated Gear 360: the protocol of drivers/gear360/protocol.h played from the device side.
#include "drivers/fake/simulated_gear360.h"

#include <algorithm>
#include <cerrno>

#include "drivers/gear360/protocol.h"

namespace rig::drivers {

namespace {

class SimulatedTransport final : public UsbTransport {
 public:
  SimulatedTransport(std::shared_ptr<SimulatedGear360> device, uint64_t generation)
      : device_(std::move(device)), generation_(generation), info_(device_->info()) {}
  int bulkWrite(uint8_t endpoint, const uint8_t* data, int length, int) override {
    return device_->write(generation_, endpoint, data, length);
  }
  int bulkRead(uint8_t endpoint, uint8_t* data, int capacity, int timeoutMs) override {
    return device_->read(generation_, endpoint, data, capacity, timeoutMs);
  }
  UsbDeviceInfo info() const override { return info_; }

 private:
  std::shared_ptr<SimulatedGear360> device_;
  uint64_t generation_;
  UsbDeviceInfo info_;
};

}  // namespace

SimulatedGear360::SimulatedGear360(FakeUsbBus& bus, FakeClock& clock, SimulatedGear360Config config)
    : bus_(bus), clock_(clock), config_(std::move(config)), vr360_(config_.startInVr360) {}

UsbDeviceInfo SimulatedGear360::info() const {
  UsbDeviceInfo info;
  info.vendorId = gear360::kVendorId;
  info.productId = vr360_ ? gear360::kVr360ProductId : gear360::kMtpProductId;
  info.busNumber = 1;
  info.portPath = config_.portPath;
  info.serial = config_.serial;
  info.product = vr360_ ? "VR360" : "Gear 360 (SM-R210)";
  return info;
}

std::unique_ptr<UsbTransport> SimulatedGear360::openTransport(int interfaceNumber, int& error) {
  if (!present_) {
    error = -ENODEV;
    return nullptr;
  }
  if (interfaceNumber != gear360::kInterface) {
    error = -EINVAL;
    return nullptr;
  }
  error = 0;
  return std::make_unique<SimulatedTransport>(shared_from_this(), generation_);
}

void SimulatedGear360::reenumerate(bool toVr360) {
  bus_.unplug(config_.portPath);
  ++generation_;  // old handles are dead
  vr360_ = toVr360;
  streaming_ = false;
  sessionOpen_ = false;
  replies_.clear();
  stream_.clear();
  bus_.plug(shared_from_this());
}

void SimulatedGear360::replug() {
  ++generation_;
  present_ = true;
  vr360_ = config_.startInVr360;
  streaming_ = false;
  replies_.clear();
  stream_.clear();
  config_.unplugAtVideoChunk.reset();
  bus_.plug(shared_from_this());
}

void SimulatedGear360::answerPtp(const uint8_t* data, int length) {
  gear360::PtpContainer command;
  if (gear360::decodePtpContainer(data, size_t(length), command) != 0 ||
      command.type != gear360::kPtpCommand) {
    return;  // a real device would stall; the driver then times out
  }
  ptpOperations_.push_back(command.code);
  auto respond = [&](uint16_t code) {
    gear360::PtpContainer response;
    response.type = gear360::kPtpResponse;
    response.code = code;
    response.transactionId = command.transactionId;
    const auto bytes = gear360::encodePtpContainer(response);
    replies_.insert(replies_.end(), bytes.begin(), bytes.end());
  };
  auto sendData = [&](std::vector<uint8_t> payload) {
    gear360::PtpContainer dataContainer;
    dataContainer.type = gear360::kPtpData;
    dataContainer.code = command.code;
    dataContainer.transactionId = command.transactionId;
    dataContainer.payload = std::move(payload);
    const auto bytes = gear360::encodePtpContainer(dataContainer);
    replies_.insert(replies_.end(), bytes.begin(), bytes.end());
  };
  switch (command.code) {
    case gear360::kCloseSession:
      respond(sessionOpen_ ? gear360::kPtpResponseOk : gear360::kPtpSessionNotOpen);
      sessionOpen_ = false;
      break;
    case gear360::kOpenSession:
      sessionOpen_ = true;
      respond(gear360::kPtpResponseOk);
      break;
    case gear360::kGetDevicePropDesc:
      if (config_.refuseModeSwitch) {
        respond(0x2005);  // OperationNotSupported
      } else {
        sendData({0x07, 0xD4, 0x02, 0x00, 0x01});
        respond(gear360::kPtpResponseOk);
      }
      break;
    case gear360::kGetObjectInfo:
      sendData(std::vector<uint8_t>(52, 0));
      respond(gear360::kPtpResponseOk);
      // The camera leaves MTP mode once this answer has been read.
      switchAfterReply_ = true;
      break;
    default:
      respond(0x2005);
  }
}

void SimulatedGear360::answerCommand(const std::string& text) {
  commands_.push_back(text);
  if (config_.silentCommands) return;
  std::string reply;
  if (text.rfind("CCTRL SET STATUS STREAM QUALITY PROFILE ", 0) == 0) {
    profile_ = std::atoi(text.c_str() + 40);
    reply = "OK";
  } else if (text.rfind("CCTRL SET STATUS LENS MODE ", 0) == 0) {
    reply = "OK";
  } else if (text == gear360::kStreamStartCommand) {
    streaming_ = true;
    streamStartNs_ = clock_.nowNs();
    videoSent_ = 0;
    stream_.insert(stream_.end(), config_.leadingGarbage, 0xA5);
    reply = "OK";
  } else if (text == gear360::kOpticalMetadataCommand) {
    reply = "LENS 0 195.0 LENS 1 195.0";
  } else {
    return;  // what the real camera does with an unknown command is not known
  }
  const auto bytes = gear360::frameReply(reply);
  replies_.insert(replies_.end(), bytes.begin(), bytes.end());
}

int SimulatedGear360::write(uint64_t generation, uint8_t endpoint, const uint8_t* data,
                            int length) {
  if (!present_ || generation != generation_) return -ENODEV;
  if (endpoint != (vr360_ ? gear360::kCommandOut : gear360::kMtpOut)) return -EPIPE;
  if (!vr360_) {
    answerPtp(data, length);
    return length;
  }
  std::string text;
  if (gear360::parseCommand(data, size_t(length), text) == 0) answerCommand(text);
  return length;
}

void SimulatedGear360::appendChunk(const char* tag, const std::vector<uint8_t>& payload) {
  stream_.insert(stream_.end(), tag, tag + 4);
  const uint32_t size = static_cast<uint32_t>(payload.size());
  for (int shift = 24; shift >= 0; shift -= 8) stream_.push_back(uint8_t(size >> shift));
  stream_.insert(stream_.end(), payload.begin(), payload.end());
}

int SimulatedGear360::deliver(std::deque<uint8_t>& queue, uint8_t* data, int capacity, bool vary) {
  size_t n = std::min(queue.size(), size_t(capacity));
  if (vary) {
    random_ ^= random_ << 13;
    random_ ^= random_ >> 7;
    random_ ^= random_ << 17;
    n = std::min(n, size_t(1 + random_ % config_.maxTransfer));
  }
  std::copy(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(n), data);
  queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(n));
  return static_cast<int>(n);
}

int SimulatedGear360::read(uint64_t generation, uint8_t endpoint, uint8_t* data, int capacity,
                           int timeoutMs) {
  if (!present_ || generation != generation_) return -ENODEV;
  const int64_t deadline = clock_.nowNs() + int64_t{timeoutMs} * 1000000;
  if (!vr360_) {
    if (endpoint != gear360::kMtpIn) return -EPIPE;
    if (replies_.empty()) {
      clock_.sleepUntilNs(deadline);
      return -ETIMEDOUT;
    }
    // One container per read, as a device ends each with a short packet.
    gear360::PtpContainer container;
    const uint32_t length = uint32_t(replies_[0]) | (uint32_t(replies_[1]) << 8) |
                            (uint32_t(replies_[2]) << 16) | (uint32_t(replies_[3]) << 24);
    const int n = deliver(replies_, data, std::min<int>(capacity, int(length)), false);
    if (switchAfterReply_ && replies_.empty()) {
      switchAfterReply_ = false;
      reenumerate(true);
    }
    return n;
  }
  if (endpoint == gear360::kReplyIn) {
    if (replies_.empty()) {
      clock_.sleepUntilNs(deadline);
      return -ETIMEDOUT;
    }
    return deliver(replies_, data, capacity, false);
  }
  if (endpoint != gear360::kStreamIn) return -EPIPE;
  const auto& profiles = gear360::streamProfiles();
  double fps = 15;
  for (const auto& p : profiles) {
    if (p.profile == profile_) fps = p.fps;
  }
  const int64_t periodNs = static_cast<int64_t>(1e9 / fps);
  while (stream_.empty()) {
    if (!streaming_) {
      clock_.sleepUntilNs(deadline);
      return -ETIMEDOUT;
    }
    const int64_t due = streamStartNs_ + videoSent_ * periodNs;
    if (due > deadline) {
      clock_.sleepUntilNs(deadline);
      return -ETIMEDOUT;
    }
    clock_.sleepUntilNs(due);
    if (config_.unplugAtVideoChunk && *config_.unplugAtVideoChunk == videoSent_) {
      present_ = false;
      bus_.unplug(config_.portPath);
      return -ENODEV;
    }
    // 8-byte prefix (here: the device time in microseconds), then the HEVC access unit.
    const std::vector<uint8_t>* packet =
        config_.videoPackets.empty()
            ? nullptr
            : &config_.videoPackets[size_t(videoSent_) % config_.videoPackets.size()];
    const size_t bodySize = packet ? packet->size() : 3000 + size_t(videoSent_ % 7) * 100;
    std::vector<uint8_t> payload;
    payload.reserve(8 + bodySize);
    const uint64_t deviceUs = uint64_t(videoSent_) * uint64_t(periodNs / 1000);
    for (int i = 0; i < 8; ++i) payload.push_back(uint8_t(deviceUs >> (8 * i)));
    if (packet) {
      payload.insert(payload.end(), packet->begin(), packet->end());
    } else {
      payload.resize(8 + bodySize, uint8_t(videoSent_));
    }
    appendChunk("00VD", payload);
    appendChunk("00AU", std::vector<uint8_t>(256, 0x11));
    ++videoSent_;
  }
  return deliver(stream_, data, capacity, true);
}

}  // namespace rig::drivers
