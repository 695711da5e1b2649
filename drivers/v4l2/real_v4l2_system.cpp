// V4l2System on the real kernel: libv4l2 calls, errno turned into -errno here, once.
#include <fcntl.h>
#include <libv4l2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "drivers/v4l2/v4l2_system.h"

namespace rig::drivers {
namespace {

class RealV4l2System final : public V4l2System {
 public:
  int open(const std::string& path, int flags) override {
    const int fd = v4l2_open(path.c_str(), flags);
    return fd < 0 ? -errno : fd;
  }
  int close(int fd) override { return v4l2_close(fd) < 0 ? -errno : 0; }
  int ioctl(int fd, unsigned long request, void* argument) override {
    int result;
    do {
      result = v4l2_ioctl(fd, request, argument);
    } while (result < 0 && errno == EINTR);
    return result < 0 ? -errno : 0;
  }
  void* mmap(size_t length, int protection, int flags, int fd, int64_t offset,
             int& error) override {
    void* address = v4l2_mmap(nullptr, length, protection, flags, fd, offset);
    if (address == MAP_FAILED) {
      error = -errno;
      return nullptr;
    }
    error = 0;
    return address;
  }
  int munmap(void* address, size_t length) override {
    return v4l2_munmap(address, length) < 0 ? -errno : 0;
  }
  int poll(int fd, short events, int timeoutMs, short& revents) override {
    pollfd entry{fd, events, 0};
    int result;
    do {
      result = ::poll(&entry, 1, timeoutMs);
    } while (result < 0 && errno == EINTR);
    if (result < 0) return -errno;
    revents = entry.revents;
    return result;
  }
  std::string usbSerial(const std::string& devicePath) override {
    // /sys/class/video4linux/videoN/device is the USB interface; its parent is the device.
    namespace fs = std::filesystem;
    const std::string node = fs::path(devicePath).filename().string();
    std::error_code error;
    const fs::path interface = fs::canonical("/sys/class/video4linux/" + node + "/device", error);
    if (error) return "";
    std::ifstream serial(interface.parent_path() / "serial");
    std::string text;
    std::getline(serial, text);
    return text;
  }
  std::vector<std::string> videoNodes() override {
    std::vector<std::string> nodes;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator("/dev", error)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("video", 0) == 0) nodes.push_back(entry.path().string());
    }
    std::sort(nodes.begin(), nodes.end());
    return nodes;
  }
};

}  // namespace

V4l2System& realV4l2System() {
  static RealV4l2System system;
  return system;
}

}  // namespace rig::drivers
