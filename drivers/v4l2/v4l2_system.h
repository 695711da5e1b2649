// The thin system-call interface under the V4L2 driver (open, close, ioctl, mmap, munmap,
// poll), so the real driver code runs against a fake that implements the V4L2 semantics.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rig::drivers {

// Every call returns its result or -errno (never -1 with errno), so callers pass errors on.
class V4l2System {
 public:
  virtual ~V4l2System() = default;
  // A file descriptor >= 0, or -errno.
  virtual int open(const std::string& path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* argument) = 0;
  // nullptr on failure, with `error` = -errno.
  virtual void* mmap(size_t length, int protection, int flags, int fd, int64_t offset,
                     int& error) = 0;
  virtual int munmap(void* address, size_t length) = 0;
  // > 0 ready (revents set), 0 timeout, -errno.
  virtual int poll(int fd, short events, int timeoutMs, short& revents) = 0;
  // The USB serial number of the device behind a video node (from sysfs); "" when unknown.
  virtual std::string usbSerial(const std::string& devicePath) = 0;
  // Every /dev/video* node, sorted.
  virtual std::vector<std::string> videoNodes() = 0;
};

// The kernel, through libv4l2 (which also converts formats for cameras that need it).
V4l2System& realV4l2System();

}  // namespace rig::drivers
