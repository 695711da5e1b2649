// The fake USB bus: a map from port path to device, with hotplug notifications.
#include "drivers/fake/fake_usb_bus.h"

#include <cerrno>

namespace rig::drivers {

int FakeUsbBus::open() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  open_ = true;
  return 0;
}

void FakeUsbBus::close() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  open_ = false;
  hotplugs_.clear();
}

static bool matches(const UsbDeviceInfo& info, uint16_t vendorId, uint16_t productId) {
  return info.vendorId == vendorId && (productId == 0 || info.productId == productId);
}

std::vector<UsbDeviceInfo> FakeUsbBus::devices(uint16_t vendorId, uint16_t productId) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  std::vector<UsbDeviceInfo> result;
  for (const auto& [port, device] : devices_) {
    const UsbDeviceInfo info = device->info();
    if (matches(info, vendorId, productId)) result.push_back(info);
  }
  return result;
}

int FakeUsbBus::addHotplug(uint16_t vendorId, uint16_t productId, HotplugCallback callback) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!open_) return -EBADF;
  const int handle = nextHandle_++;
  hotplugs_[handle] = {vendorId, productId, std::move(callback)};
  return handle;
}

void FakeUsbBus::removeHotplug(int handle) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  hotplugs_.erase(handle);
}

std::unique_ptr<UsbTransport> FakeUsbBus::openDevice(const std::string& portPath,
                                                     int interfaceNumber, int& error) {
  std::shared_ptr<FakeUsbDevice> device;
  {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    auto it = devices_.find(portPath);
    if (!open_ || it == devices_.end()) {
      error = open_ ? -ENODEV : -EBADF;
      return nullptr;
    }
    device = it->second;
  }
  return device->openTransport(interfaceNumber, error);
}

int FakeUsbBus::resetDevice(const std::string& portPath) {
  std::shared_ptr<FakeUsbDevice> device;
  {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    auto it = devices_.find(portPath);
    if (it == devices_.end()) return -ENODEV;
    device = it->second;
  }
  return device->reset();
}

void FakeUsbBus::notify(const UsbDeviceInfo& info, bool arrived) {
  std::vector<HotplugCallback> callbacks;
  {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    for (const auto& [handle, hotplug] : hotplugs_) {
      if (matches(info, hotplug.vendorId, hotplug.productId)) callbacks.push_back(hotplug.callback);
    }
  }
  for (const auto& callback : callbacks) callback(info, arrived);
}

void FakeUsbBus::plug(std::shared_ptr<FakeUsbDevice> device) {
  const UsbDeviceInfo info = device->info();
  {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    devices_[info.portPath] = std::move(device);
  }
  notify(info, true);
}

void FakeUsbBus::unplug(const std::string& portPath) {
  UsbDeviceInfo info;
  {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    auto it = devices_.find(portPath);
    if (it == devices_.end()) return;
    info = it->second->info();
    devices_.erase(it);
  }
  notify(info, false);
}

bool FakeUsbBus::hasDevice(const std::string& portPath) const {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return devices_.count(portPath) > 0;
}

}  // namespace rig::drivers
