// A fake USB bus: devices plugged and unplugged by tests, hotplug callbacks, and transports
// that the devices themselves implement (the simulated Gear 360).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "drivers/usb_bus.h"

namespace rig::drivers {

// A device that can sit on the fake bus.
class FakeUsbDevice {
 public:
  virtual ~FakeUsbDevice() = default;
  virtual UsbDeviceInfo info() const = 0;
  virtual std::unique_ptr<UsbTransport> openTransport(int interfaceNumber, int& error) = 0;
  virtual int reset() { return 0; }
};

class FakeUsbBus final : public UsbBus {
 public:
  int open() override;
  void close() override;
  std::vector<UsbDeviceInfo> devices(uint16_t vendorId, uint16_t productId) override;
  int addHotplug(uint16_t vendorId, uint16_t productId, HotplugCallback callback) override;
  void removeHotplug(int handle) override;
  std::unique_ptr<UsbTransport> openDevice(const std::string& portPath, int interfaceNumber,
                                           int& error) override;
  int resetDevice(const std::string& portPath) override;

  // Plugging calls the matching hotplug callbacks synchronously, on the caller's thread
  // (libusb calls them on its event thread instead).
  void plug(std::shared_ptr<FakeUsbDevice> device);
  void unplug(const std::string& portPath);
  bool hasDevice(const std::string& portPath) const;

 private:
  struct Hotplug {
    uint16_t vendorId, productId;
    HotplugCallback callback;
  };
  void notify(const UsbDeviceInfo& info, bool arrived);

  mutable std::recursive_mutex mutex_;
  bool open_ = false;
  std::map<std::string, std::shared_ptr<FakeUsbDevice>> devices_;
  std::map<int, Hotplug> hotplugs_;
  int nextHandle_ = 1;
};

}  // namespace rig::drivers
