// Gear 360 protocol framing: PTP containers for the mode switch, CCTRL commands and replies.
#include "drivers/gear360/protocol.h"

#include <cerrno>

namespace rig::drivers::gear360 {
namespace {

void put16(std::vector<uint8_t>& out, uint16_t v) {
  out.push_back(uint8_t(v));
  out.push_back(uint8_t(v >> 8));
}

void put32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
}

uint32_t get32(const uint8_t* p) {
  return uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) | (uint32_t{p[3]} << 24);
}

uint16_t get16(const uint8_t* p) {
  return uint16_t(p[0] | (p[1] << 8));
}

constexpr uint8_t kStx = 0x02;
constexpr uint8_t kEtx = 0x03;
constexpr const char* kCommandPrefix = "CCTRL ";

}  // namespace

std::vector<uint8_t> encodePtpContainer(const PtpContainer& container) {
  std::vector<uint8_t> out;
  put32(out, static_cast<uint32_t>(12 + container.payload.size()));
  put16(out, container.type);
  put16(out, container.code);
  put32(out, container.transactionId);
  out.insert(out.end(), container.payload.begin(), container.payload.end());
  return out;
}

std::vector<uint8_t> encodePtpCommand(uint16_t operation, uint32_t transactionId,
                                      const std::vector<uint32_t>& parameters) {
  PtpContainer container;
  container.type = kPtpCommand;
  container.code = operation;
  container.transactionId = transactionId;
  for (uint32_t p : parameters) put32(container.payload, p);
  return encodePtpContainer(container);
}

int decodePtpContainer(const uint8_t* data, size_t size, PtpContainer& container) {
  if (size < 12) return -EBADMSG;
  const uint32_t length = get32(data);
  if (length < 12 || length != size) return -EBADMSG;
  container.type = get16(data + 4);
  container.code = get16(data + 6);
  container.transactionId = get32(data + 8);
  container.payload.assign(data + 12, data + size);
  if (container.type < kPtpCommand || container.type > kPtpResponse + 1) return -EBADMSG;
  return 0;
}

std::vector<ModeSwitchStep> modeSwitchSequence() {
  return {{kCloseSession, 1, {}, "CloseSession"},
          {kOpenSession, 0, {1}, "OpenSession"},
          {kGetDevicePropDesc, 1, {kModeSwitchProperty}, "GetDevicePropDesc(0xD407)"},
          {kGetObjectInfo, 2, {kModeSwitchObject}, "GetObjectInfo(0xFFFFFFFE)"},
          {kCloseSession, 3, {}, "CloseSession"}};
}

std::vector<uint8_t> frameCommand(const std::string& text) {
  if (text.size() > kMaxCommandLength || text.rfind(kCommandPrefix, 0) != 0) return {};
  std::vector<uint8_t> out = {0x01, 0x00, static_cast<uint8_t>(text.size()), kStx};
  out.insert(out.end(), text.begin(), text.end());
  out.push_back(kEtx);
  return out;
}

int parseCommand(const uint8_t* data, size_t size, std::string& text) {
  if (size < 5 || data[0] != 0x01 || data[1] != 0x00 || data[3] != kStx) return -EBADMSG;
  const size_t n = data[2];
  if (size != n + 5 || data[4 + n] != kEtx) return -EBADMSG;
  text.assign(reinterpret_cast<const char*>(data + 4), n);
  return 0;
}

std::vector<uint8_t> frameReply(const std::string& text) {
  std::vector<uint8_t> out = {0x01, 0x00, static_cast<uint8_t>(text.size() & 0xff), 0x00, kStx};
  out.insert(out.end(), text.begin(), text.end());
  out.push_back(kEtx);
  return out;
}

int parseReply(const uint8_t* data, size_t size, std::string& text) {
  if (size < kReplyHeaderSize + 2 || data[kReplyHeaderSize] != kStx) return -EBADMSG;
  for (size_t i = kReplyHeaderSize + 1; i < size; ++i) {
    if (data[i] == kEtx) {
      text.assign(reinterpret_cast<const char*>(data + kReplyHeaderSize + 1),
                  i - kReplyHeaderSize - 1);
      return 0;
    }
  }
  return -EBADMSG;
}

std::string streamQualityCommand(int profile) {
  return "CCTRL SET STATUS STREAM QUALITY PROFILE " + std::to_string(profile);
}

std::string lensModeCommand(int mode) {
  return "CCTRL SET STATUS LENS MODE " + std::to_string(mode);
}

const std::vector<StreamProfile>& streamProfiles() {
  static const std::vector<StreamProfile> profiles = {
      {0, 2560, 1280, 15, true}, {1, 1920, 960, 30, true}, {2, 1920, 960, 15, true}};
  return profiles;
}

}  // namespace rig::drivers::gear360
