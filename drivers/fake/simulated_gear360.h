// A simulated Samsung Gear 360 (2017) on the fake USB bus: answers the PTP mode switch,
// re-enumerates as the VR360 device, replies to CCTRL commands and streams chunked video
// (real HEVC packets when the test supplies them) split across bulk transfers.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/fake/fake_clock.h"
#include "drivers/fake/fake_usb_bus.h"

namespace rig::drivers {

struct SimulatedGear360Config {
  std::string portPath = "1-1.2";
  std::string serial = "R210SIM0001";
  bool startInVr360 = false;
  // Video payloads (HEVC access units) to stream, cycled; empty: made-up bytes.
  std::vector<std::vector<uint8_t>> videoPackets;
  size_t maxTransfer = 16384;  // largest bulk read answered; sizes vary below it
  size_t leadingGarbage = 0;   // junk before the first chunk, as when joining mid-stream
  std::optional<int> unplugAtVideoChunk;
  bool refuseModeSwitch = false;  // GetDevicePropDesc answered "operation not supported"
  bool silentCommands = false;    // never replies to commands (they time out)
};

class SimulatedGear360 final : public FakeUsbDevice,
                               public std::enable_shared_from_this<SimulatedGear360> {
 public:
  SimulatedGear360(FakeUsbBus& bus, FakeClock& clock, SimulatedGear360Config config);

  UsbDeviceInfo info() const override;
  std::unique_ptr<UsbTransport> openTransport(int interfaceNumber, int& error) override;

  // Inspection for tests.
  const std::vector<std::string>& commands() const { return commands_; }
  const std::vector<uint16_t>& ptpOperations() const { return ptpOperations_; }
  int videoChunksSent() const { return videoSent_; }
  bool streaming() const { return streaming_; }
  bool inVr360Mode() const { return vr360_; }
  // Plugs it in again after an unplug (as the same camera, in MTP mode).
  void replug();

  // Called by its transports.
  int write(uint64_t generation, uint8_t endpoint, const uint8_t* data, int length);
  int read(uint64_t generation, uint8_t endpoint, uint8_t* data, int capacity, int timeoutMs);

 private:
  void answerPtp(const uint8_t* data, int length);
  void answerCommand(const std::string& text);
  void appendChunk(const char* tag, const std::vector<uint8_t>& payload);
  void reenumerate(bool toVr360);
  int deliver(std::deque<uint8_t>& queue, uint8_t* data, int capacity, bool vary);

  FakeUsbBus& bus_;
  FakeClock& clock_;
  SimulatedGear360Config config_;
  uint64_t generation_ = 1;
  bool vr360_;
  bool present_ = true;
  bool sessionOpen_ = false;
  bool switchAfterReply_ = false;
  int profile_ = 2;
  bool streaming_ = false;
  int64_t streamStartNs_ = 0;
  int videoSent_ = 0;
  uint64_t random_ = 88172645463325252ULL;
  std::deque<uint8_t> replies_;  // 0x82 in VR360 mode, PTP containers in MTP mode
  std::deque<uint8_t> stream_;   // 0x81 in VR360 mode
  std::vector<std::string> commands_;
  std::vector<uint16_t> ptpOperations_;
};

}  // namespace rig::drivers
