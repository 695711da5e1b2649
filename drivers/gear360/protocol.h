// Everything known about the Samsung Gear 360 (2017, SM-R210) USB protocol, in one place.
// Source: one public Windows client; NOT verified on Linux or on a real camera (see
// drivers/README.md). Anything the camera answers that does not fit is reported as an error.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rig::drivers::gear360 {

constexpr uint16_t kVendorId = 0x04e8;
constexpr uint16_t kMtpProductId = 0x6860;    // as plugged in: an MTP device
constexpr uint16_t kVr360ProductId = 0xa50c;  // after the mode switch: "VR360", one interface

// VR360 mode endpoints.
constexpr uint8_t kCommandOut = 0x02;
constexpr uint8_t kReplyIn = 0x82;
constexpr uint8_t kStreamIn = 0x81;
constexpr int kInterface = 0;
// MTP mode bulk endpoints: the usual MTP layout; unverified for this camera.
constexpr uint8_t kMtpOut = 0x02;
constexpr uint8_t kMtpIn = 0x81;

// PTP container types and the operations of the mode switch.
enum PtpContainerType : uint16_t { kPtpCommand = 1, kPtpData = 2, kPtpResponse = 3 };
enum PtpOperation : uint16_t {
  kOpenSession = 0x1002,
  kCloseSession = 0x1003,
  kGetObjectInfo = 0x1008,
  kGetDevicePropDesc = 0x1014,
};
constexpr uint16_t kPtpResponseOk = 0x2001;
constexpr uint16_t kPtpSessionNotOpen = 0x2003;
constexpr uint32_t kModeSwitchProperty = 0xD407;
constexpr uint32_t kModeSwitchObject = 0xFFFFFFFE;

struct PtpContainer {
  uint16_t type = 0;
  uint16_t code = 0;
  uint32_t transactionId = 0;
  std::vector<uint8_t> payload;  // parameters or data, as sent
};

// u32 length, u16 type, u16 code, u32 transaction id, then u32 parameters; little endian.
std::vector<uint8_t> encodePtpCommand(uint16_t operation, uint32_t transactionId,
                                      const std::vector<uint32_t>& parameters);
std::vector<uint8_t> encodePtpContainer(const PtpContainer& container);
// 0, or -EBADMSG when the bytes are not one whole container.
int decodePtpContainer(const uint8_t* data, size_t size, PtpContainer& container);

struct ModeSwitchStep {
  uint16_t operation;
  uint32_t transactionId;
  std::vector<uint32_t> parameters;
  const char* name;
};

// The sequence that client sends: CloseSession, OpenSession(1), GetDevicePropDesc(0xD407),
// GetObjectInfo(0xFFFFFFFE), CloseSession, with transaction ids 1, 0, 1, 2, 3.
std::vector<ModeSwitchStep> modeSwitchSequence();

// Commands: ASCII text starting with "CCTRL ", framed 01 00 <n> 02 <text> 03 with n the text
// length (so at most 255 bytes).
constexpr size_t kMaxCommandLength = 255;
// Empty when the text is too long or does not start with "CCTRL ".
std::vector<uint8_t> frameCommand(const std::string& text);
// The reverse, for the simulated camera; -EBADMSG when it is not one framed command.
int parseCommand(const uint8_t* data, size_t size, std::string& text);

// Replies: a 4-byte header (content unknown; not checked), STX 0x02, text, ETX 0x03.
constexpr size_t kReplyHeaderSize = 4;
std::vector<uint8_t> frameReply(const std::string& text);
// 0 and the text, or -EBADMSG (too short, no STX where expected, no ETX).
int parseReply(const uint8_t* data, size_t size, std::string& text);

std::string streamQualityCommand(int profile);
std::string lensModeCommand(int mode);  // 0 dual, 1 front, 2 rear
constexpr const char* kStreamStartCommand = "CCTRL STREAM START";
constexpr const char* kOpticalMetadataCommand = "CCTRL GET STATUS OPTICAL METADATA";

struct StreamProfile {
  int profile;
  int width;
  int height;
  double fps;
  bool dual;
};
// 0: dual 2560x1280 @ 15, 1: dual 1920x960 @ 30, 2: dual 1920x960 @ 15 (50-52: single lens,
// sizes not documented, so not offered).
const std::vector<StreamProfile>& streamProfiles();

}  // namespace rig::drivers::gear360
