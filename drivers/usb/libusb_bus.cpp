// LibusbBus: libusb errors become -errno here, once; handles are RAII through CHandle.
#include "drivers/usb/libusb_bus.h"

#include <libusb.h>

#include <atomic>
#include <cerrno>
#include <map>
#include <mutex>
#include <thread>

#include "drivers/c_handle.h"
#include "drivers/log.h"

namespace rig::drivers {
namespace {

int errnoFromLibusb(int error) {
  switch (error) {
    case LIBUSB_SUCCESS:
      return 0;
    case LIBUSB_ERROR_IO:
      return -EIO;
    case LIBUSB_ERROR_INVALID_PARAM:
      return -EINVAL;
    case LIBUSB_ERROR_ACCESS:
      return -EACCES;
    case LIBUSB_ERROR_NO_DEVICE:
      return -ENODEV;
    case LIBUSB_ERROR_NOT_FOUND:
      return -ENOENT;
    case LIBUSB_ERROR_BUSY:
      return -EBUSY;
    case LIBUSB_ERROR_TIMEOUT:
      return -ETIMEDOUT;
    case LIBUSB_ERROR_OVERFLOW:
      return -EOVERFLOW;
    case LIBUSB_ERROR_PIPE:
      return -EPIPE;
    case LIBUSB_ERROR_INTERRUPTED:
      return -EINTR;
    case LIBUSB_ERROR_NO_MEM:
      return -ENOMEM;
    case LIBUSB_ERROR_NOT_SUPPORTED:
      return -ENOTSUP;
    default:
      return -EIO;
  }
}

void freeDeviceList(libusb_device** list) {
  libusb_free_device_list(list, 1);
}

using ContextHandle = CHandle<libusb_context, libusb_exit>;
using DeviceHandle = CHandle<libusb_device_handle, libusb_close>;
using DeviceList = CHandle<libusb_device*, freeDeviceList>;

std::string portPathOf(libusb_device* device) {
  uint8_t ports[8];
  const int count = libusb_get_port_numbers(device, ports, sizeof ports);
  std::string path = std::to_string(libusb_get_bus_number(device));
  for (int i = 0; i < count; ++i) path += (i == 0 ? "-" : ".") + std::to_string(ports[i]);
  return path;
}

std::string stringDescriptor(libusb_device_handle* handle, uint8_t index) {
  if (!handle || index == 0) return "";
  unsigned char text[256];
  const int n = libusb_get_string_descriptor_ascii(handle, index, text, sizeof text);
  return n > 0 ? std::string(reinterpret_cast<char*>(text), size_t(n)) : "";
}

// Reading strings needs the device opened; without permission they stay empty.
UsbDeviceInfo infoOf(libusb_device* device, bool readStrings) {
  UsbDeviceInfo info;
  libusb_device_descriptor descriptor{};
  libusb_get_device_descriptor(device, &descriptor);
  info.vendorId = descriptor.idVendor;
  info.productId = descriptor.idProduct;
  info.busNumber = libusb_get_bus_number(device);
  info.portPath = portPathOf(device);
  if (readStrings) {
    libusb_device_handle* raw = nullptr;
    if (libusb_open(device, &raw) == 0) {
      DeviceHandle handle(raw);
      info.serial = stringDescriptor(handle.get(), descriptor.iSerialNumber);
      info.product = stringDescriptor(handle.get(), descriptor.iProduct);
    }
  }
  return info;
}

class LibusbTransport final : public UsbTransport {
 public:
  LibusbTransport(DeviceHandle handle, int interfaceNumber, UsbDeviceInfo info)
      : handle_(std::move(handle)), interface_(interfaceNumber), info_(std::move(info)) {}
  ~LibusbTransport() override { libusb_release_interface(handle_.get(), interface_); }

  int bulkWrite(uint8_t endpoint, const uint8_t* data, int length, int timeoutMs) override {
    return transfer(endpoint, const_cast<uint8_t*>(data), length, timeoutMs);
  }
  int bulkRead(uint8_t endpoint, uint8_t* data, int capacity, int timeoutMs) override {
    return transfer(endpoint, data, capacity, timeoutMs);
  }
  UsbDeviceInfo info() const override { return info_; }

 private:
  int transfer(uint8_t endpoint, uint8_t* data, int length, int timeoutMs) {
    int transferred = 0;
    const int result = libusb_bulk_transfer(handle_.get(), endpoint, data, length, &transferred,
                                            static_cast<unsigned>(std::max(timeoutMs, 1)));
    // A timeout after part of the data is still data.
    if (result == LIBUSB_ERROR_TIMEOUT && transferred > 0) return transferred;
    return result == 0 ? transferred : errnoFromLibusb(result);
  }

  DeviceHandle handle_;
  int interface_;
  UsbDeviceInfo info_;
};

class LibusbBus final : public UsbBus {
 public:
  ~LibusbBus() override { close(); }

  int open() override {
    if (context_) return 0;
    libusb_context* raw = nullptr;
    if (int e = libusb_init(&raw)) return errnoFromLibusb(e);
    context_.reset(raw);
    running_ = true;
    events_ = std::thread([this] { handleEvents(); });
    return 0;
  }

  void close() override {
    if (!context_) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& [handle, entry] : hotplugs_)
        libusb_hotplug_deregister_callback(context_.get(), handle);
      hotplugs_.clear();
    }
    running_ = false;
    libusb_interrupt_event_handler(context_.get());
    events_.join();
    context_.reset();
  }

  std::vector<UsbDeviceInfo> devices(uint16_t vendorId, uint16_t productId) override {
    std::vector<UsbDeviceInfo> result;
    if (!context_) return result;
    libusb_device** raw = nullptr;
    const ssize_t count = libusb_get_device_list(context_.get(), &raw);
    if (count < 0) {
      logError(errorText("usb: cannot list devices", errnoFromLibusb(int(count))));
      return result;
    }
    DeviceList list(raw);
    for (ssize_t i = 0; i < count; ++i) {
      libusb_device_descriptor descriptor{};
      if (libusb_get_device_descriptor(list.get()[i], &descriptor) != 0) continue;
      if (descriptor.idVendor != vendorId || (productId && descriptor.idProduct != productId)) {
        continue;
      }
      result.push_back(infoOf(list.get()[i], true));
    }
    return result;
  }

  int addHotplug(uint16_t vendorId, uint16_t productId, HotplugCallback callback) override {
    if (!context_) return -EBADF;
    if (!libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)) return -ENOTSUP;
    auto entry = std::make_unique<HotplugCallback>(std::move(callback));
    libusb_hotplug_callback_handle handle = 0;
    const int result = libusb_hotplug_register_callback(
        context_.get(),
        static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED |
                                          LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
        LIBUSB_HOTPLUG_NO_FLAGS, vendorId, productId ? productId : LIBUSB_HOTPLUG_MATCH_ANY,
        LIBUSB_HOTPLUG_MATCH_ANY, &LibusbBus::onHotplug, entry.get(), &handle);
    if (result != 0) return errnoFromLibusb(result);
    std::lock_guard<std::mutex> lock(mutex_);
    hotplugs_[handle] = std::move(entry);
    return handle;
  }

  void removeHotplug(int handle) override {
    if (!context_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = hotplugs_.find(handle);
    if (it == hotplugs_.end()) return;
    // Deregistered before its callback object goes, so the event thread never sees it freed.
    libusb_hotplug_deregister_callback(context_.get(), handle);
    hotplugs_.erase(it);
  }

  std::unique_ptr<UsbTransport> openDevice(const std::string& portPath, int interfaceNumber,
                                           int& error) override {
    DeviceHandle handle;
    UsbDeviceInfo info;
    error = openByPort(portPath, handle, info);
    if (error) return nullptr;
    // Let libusb unbind a kernel driver (usb-storage, MTP via cdc) while we hold the interface.
    libusb_set_auto_detach_kernel_driver(handle.get(), 1);
    if (int e = libusb_claim_interface(handle.get(), interfaceNumber)) {
      error = errnoFromLibusb(e);
      return nullptr;
    }
    return std::make_unique<LibusbTransport>(std::move(handle), interfaceNumber, info);
  }

  int resetDevice(const std::string& portPath) override {
    DeviceHandle handle;
    UsbDeviceInfo info;
    if (int e = openByPort(portPath, handle, info)) return e;
    const int result = libusb_reset_device(handle.get());
    // NOT_FOUND: it re-enumerated as something else; the caller discovers it again.
    return result == LIBUSB_ERROR_NOT_FOUND ? 0 : errnoFromLibusb(result);
  }

 private:
  static int LIBUSB_CALL onHotplug(libusb_context*, libusb_device* device,
                                   libusb_hotplug_event event, void* user) {
    // Called on the event thread: no blocking I/O here, so no string descriptors.
    const auto& callback = *static_cast<HotplugCallback*>(user);
    callback(infoOf(device, false), event == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED);
    return 0;
  }

  int openByPort(const std::string& portPath, DeviceHandle& handle, UsbDeviceInfo& info) {
    if (!context_) return -EBADF;
    libusb_device** raw = nullptr;
    const ssize_t count = libusb_get_device_list(context_.get(), &raw);
    if (count < 0) return errnoFromLibusb(int(count));
    DeviceList list(raw);
    for (ssize_t i = 0; i < count; ++i) {
      if (portPathOf(list.get()[i]) != portPath) continue;
      info = infoOf(list.get()[i], true);
      libusb_device_handle* opened = nullptr;
      if (int e = libusb_open(list.get()[i], &opened)) return errnoFromLibusb(e);
      handle.reset(opened);
      return 0;
    }
    return -ENODEV;
  }

  void handleEvents() {
    while (running_) {
      timeval timeout{0, 100000};
      const int result = libusb_handle_events_timeout_completed(context_.get(), &timeout, nullptr);
      if (result != 0 && result != LIBUSB_ERROR_INTERRUPTED) {
        logError(errorText("usb: event handling failed", errnoFromLibusb(result)));
        break;
      }
    }
  }

  ContextHandle context_;
  std::atomic<bool> running_{false};
  std::thread events_;
  std::mutex mutex_;
  std::map<int, std::unique_ptr<HotplugCallback>> hotplugs_;
};

}  // namespace

std::unique_ptr<UsbBus> makeLibusbBus() {
  return std::make_unique<LibusbBus>();
}

}  // namespace rig::drivers
