// The USB bus interface: enumeration and hotplug by VID/PID, device identity, bulk transfers.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rig::drivers {

struct UsbDeviceInfo {
  uint16_t vendorId = 0;
  uint16_t productId = 0;
  int busNumber = 0;
  std::string portPath;  // "1-1.2": bus, then ports from the root hub; stable per socket
  std::string serial;    // iSerialNumber string, empty when the device has none
  std::string product;

  std::string identityText() const;
};

// One opened device's bulk endpoints: the only thing protocol code (Gear 360) talks to.
// Returns bytes transferred (>= 0) or -errno: -ETIMEDOUT, -ENODEV (unplugged), -EPIPE (stall),
// -EIO.
class UsbTransport {
 public:
  virtual ~UsbTransport() = default;
  virtual int bulkWrite(uint8_t endpoint, const uint8_t* data, int length, int timeoutMs) = 0;
  virtual int bulkRead(uint8_t endpoint, uint8_t* data, int capacity, int timeoutMs) = 0;
  virtual UsbDeviceInfo info() const = 0;
};

class UsbBus {
 public:
  using HotplugCallback = std::function<void(const UsbDeviceInfo& device, bool arrived)>;

  virtual ~UsbBus() = default;
  virtual int open() = 0;
  virtual void close() = 0;
  // Devices attached now with this VID/PID (productId 0 matches any product of the vendor).
  virtual std::vector<UsbDeviceInfo> devices(uint16_t vendorId, uint16_t productId) = 0;
  // Calls `callback` (on the bus's event thread) when a matching device arrives or leaves.
  // Returns a handle >= 0 for removeHotplug, or -errno.
  virtual int addHotplug(uint16_t vendorId, uint16_t productId, HotplugCallback callback) = 0;
  virtual void removeHotplug(int handle) = 0;
  // Opens the device at `portPath` and claims `interfaceNumber`; nullptr and `error` set to
  // -errno on failure (-ENODEV when it is not there).
  virtual std::unique_ptr<UsbTransport> openDevice(const std::string& portPath, int interfaceNumber,
                                                   int& error) = 0;
  // Resets the device; it re-enumerates, and may come back with other VID/PID.
  virtual int resetDevice(const std::string& portPath) = 0;
};

}  // namespace rig::drivers
