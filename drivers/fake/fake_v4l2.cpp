// The fake V4L2 kernel: formats, buffer queues, streaming on a fake clock, controls, unplug.
#include "drivers/fake/fake_v4l2.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <deque>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/v4l2/v4l2_camera.h"

namespace rig::drivers {

namespace {

// The kernel stamps a buffer when its first packet arrives, this long before it is complete.
constexpr int64_t kLatencyNs = 8000000;

struct Control {
  uint32_t id;
  int minimum, maximum, value;
};

std::vector<Control> uvcControls() {
  return {{V4L2_CID_EXPOSURE_AUTO, 0, 3, V4L2_EXPOSURE_APERTURE_PRIORITY},
          {V4L2_CID_EXPOSURE_ABSOLUTE, 1, 5000, 156},
          {V4L2_CID_GAIN, 0, 255, 0},
          {V4L2_CID_AUTO_WHITE_BALANCE, 0, 1, 1},
          {V4L2_CID_WHITE_BALANCE_TEMPERATURE, 2800, 6500, 4600}};
}

void copyText(uint8_t* out, size_t size, const std::string& text) {
  std::memset(out, 0, size);
  std::memcpy(out, text.data(), std::min(size - 1, text.size()));
}

}  // namespace

struct FakeV4l2System::Device {
  FakeV4l2DeviceConfig config;
  bool plugged = true;
  // Current format.
  uint32_t pixelFormat = 0;
  int width = 0, height = 0;
  int fps = 0;
  std::vector<Control> controls = uvcControls();
  // Buffers.
  struct Buffer {
    std::vector<uint8_t> memory;
    uint32_t offset = 0;
    bool queued = false;
    bool mapped = false;
    v4l2_buffer done{};
  };
  std::vector<Buffer> buffers;
  std::deque<uint32_t> queued;  // indices, in QBUF order
  std::deque<uint32_t> done;
  bool streaming = false;
  int64_t streamStartNs = 0;
  uint32_t nextSequence = 0;
  uint32_t produced = 0;
  uint64_t jitterState = 12345;

  Control* control(uint32_t id) {
    for (auto& c : controls) {
      if (c.id == id) return &c;
    }
    return nullptr;
  }

  int64_t periodNs() const { return fps > 0 ? 1000000000LL / fps : 33333333; }
  int64_t frameTimeNs(uint32_t sequence) const {
    return streamStartNs + (sequence + 1) * periodNs();
  }

  bool hasMode(uint32_t format, int w, int h) const {
    for (const auto& mode : config.modes) {
      if (v4l2PixelFormat(mode.encoding) == format && mode.width == w && mode.height == h) {
        return true;
      }
    }
    return false;
  }

  size_t imageSize() const {
    return pixelFormat == V4L2_PIX_FMT_YUYV ? size_t(width) * height * 2
                                            : size_t(width) * height * 3 / 2 + 4096;
  }

  // The picture this device would capture now.
  cv::Mat renderRgb() const {
    cv::Mat scene = config.sceneRgb;
    if (scene.empty()) scene = cv::Mat(height, width, CV_8UC3, cv::Scalar(90, 120, 150));
    cv::Mat frame;
    cv::resize(scene, frame, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    const Control* autoExposure = const_cast<Device*>(this)->control(V4L2_CID_EXPOSURE_AUTO);
    double brightness = 1.0;
    if (autoExposure->value == V4L2_EXPOSURE_MANUAL) {
      brightness = const_cast<Device*>(this)->control(V4L2_CID_EXPOSURE_ABSOLUTE)->value / 156.0;
    }
    brightness *= 1.0 + const_cast<Device*>(this)->control(V4L2_CID_GAIN)->value / 64.0;
    frame.convertTo(frame, CV_8UC3, brightness);
    return frame;
  }

  void fill(Buffer& buffer, uint32_t sequence, int64_t timestampNs) {
    v4l2_buffer& b = buffer.done;
    std::memset(&b, 0, sizeof b);
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = static_cast<uint32_t>(&buffer - buffers.data());
    b.sequence = sequence;
    b.field = V4L2_FIELD_NONE;
    b.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_DONE | V4L2_BUF_FLAG_MAPPED;
    b.m.offset = buffer.offset;
    b.length = static_cast<uint32_t>(buffer.memory.size());
    b.timestamp.tv_sec = timestampNs / 1000000000;
    b.timestamp.tv_usec = (timestampNs % 1000000000) / 1000;
    const cv::Mat rgb = renderRgb();
    if (pixelFormat == V4L2_PIX_FMT_YUYV) {
      // Packed Y0 U Y1 V, BT.601 video range, as UVC cameras send it.
      uint8_t* out = buffer.memory.data();
      auto clip = [](double v) { return static_cast<uint8_t>(std::clamp(v + 0.5, 0.0, 255.0)); };
      for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; x += 2) {
          const cv::Vec3b p0 = rgb.at<cv::Vec3b>(y, x), p1 = rgb.at<cv::Vec3b>(y, x + 1);
          auto luma = [](const cv::Vec3b& p) {
            return 16 + 0.257 * p[0] + 0.504 * p[1] + 0.098 * p[2];
          };
          const double r = (p0[0] + p1[0]) / 2.0, g = (p0[1] + p1[1]) / 2.0,
                       bl = (p0[2] + p1[2]) / 2.0;
          *out++ = clip(luma(p0));
          *out++ = clip(128 - 0.148 * r - 0.291 * g + 0.439 * bl);
          *out++ = clip(luma(p1));
          *out++ = clip(128 + 0.439 * r - 0.368 * g - 0.071 * bl);
        }
      }
      b.bytesused = static_cast<uint32_t>(size_t(width) * height * 2);
    } else {
      cv::Mat bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      std::vector<uint8_t> jpeg;
      cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 92});
      const size_t used = std::min(jpeg.size(), buffer.memory.size());
      std::memcpy(buffer.memory.data(), jpeg.data(), used);
      b.bytesused = static_cast<uint32_t>(used);
    }
    if (config.truncateSequences.count(sequence)) b.bytesused /= 4;
    if (config.errorSequences.count(sequence)) b.flags |= V4L2_BUF_FLAG_ERROR;
  }

  // Captures every frame due by nowNs: into the first queued buffer, or dropped when the
  // application has none queued (the sequence number still advances, as in the kernel).
  void produceUntil(int64_t nowNs) {
    while (streaming && plugged && frameTimeNs(nextSequence) <= nowNs) {
      const uint32_t sequence = nextSequence++;
      if (config.unplugAtSequence && *config.unplugAtSequence == sequence) {
        plugged = false;
        return;
      }
      if (queued.empty()) continue;
      const uint32_t index = queued.front();
      queued.pop_front();
      jitterState = jitterState * 6364136223846793005ULL + 1442695040888963407ULL;
      const int64_t jitter =
          config.jitterNs > 0
              ? static_cast<int64_t>((jitterState >> 33) % uint64_t(2 * config.jitterNs + 1)) -
                    config.jitterNs
              : 0;
      buffers[index].queued = false;
      fill(buffers[index], sequence, frameTimeNs(sequence) - kLatencyNs + jitter);
      done.push_back(index);
      ++produced;
    }
  }
};

FakeV4l2System::FakeV4l2System(FakeClock& clock) : clock_(clock) {}
FakeV4l2System::~FakeV4l2System() = default;

void FakeV4l2System::addDevice(const std::string& path, FakeV4l2DeviceConfig config) {
  auto device = std::make_shared<Device>();
  device->config = std::move(config);
  devices_[path] = device;
}

void FakeV4l2System::unplug(const std::string& path) {
  auto it = devices_.find(path);
  if (it != devices_.end()) it->second->plugged = false;
}

void FakeV4l2System::replug(const std::string& path) {
  auto it = devices_.find(path);
  if (it == devices_.end()) return;
  // The kernel makes a new device: open descriptors keep pointing at the dead one.
  FakeV4l2DeviceConfig config = it->second->config;
  config.unplugAtSequence.reset();
  addDevice(path, config);
}

bool FakeV4l2System::pluggedIn(const std::string& path) const {
  auto it = devices_.find(path);
  return it != devices_.end() && it->second->plugged;
}

int FakeV4l2System::controlValue(const std::string& path, uint32_t id) const {
  auto it = devices_.find(path);
  if (it == devices_.end()) return -1;
  const Control* c = it->second->control(id);
  return c ? c->value : -1;
}

uint32_t FakeV4l2System::framesProduced(const std::string& path) const {
  auto it = devices_.find(path);
  return it == devices_.end() ? 0 : it->second->produced;
}

void FakeV4l2System::produceFrames(const std::string& path) {
  auto it = devices_.find(path);
  if (it != devices_.end()) it->second->produceUntil(clock_.nowNs());
}

int FakeV4l2System::open(const std::string& path, int flags) {
  auto it = devices_.find(path);
  if (it == devices_.end() || !it->second->plugged) return -ENOENT;
  if ((flags & O_ACCMODE) != O_RDWR) return -EACCES;
  const int fd = nextFd_++;
  descriptors_[fd] = it->second;
  return fd;
}

int FakeV4l2System::close(int fd) {
  auto it = descriptors_.find(fd);
  if (it == descriptors_.end()) return -EBADF;
  Device& device = *it->second;
  // Closing the streaming descriptor stops the stream and frees unmapped buffers.
  device.streaming = false;
  device.queued.clear();
  device.done.clear();
  bool anyMapped = false;
  for (const auto& buffer : device.buffers) anyMapped |= buffer.mapped;
  if (!anyMapped) device.buffers.clear();
  descriptors_.erase(it);
  return 0;
}

FakeV4l2System::Device* FakeV4l2System::deviceOf(int fd, int& error) {
  auto it = descriptors_.find(fd);
  if (it == descriptors_.end()) {
    error = -EBADF;
    return nullptr;
  }
  if (!it->second->plugged) {
    error = -ENODEV;
    return nullptr;
  }
  error = 0;
  return it->second.get();
}

int FakeV4l2System::ioctl(int fd, unsigned long request, void* argument) {
  int error = 0;
  Device* device = deviceOf(fd, error);
  if (!device) return error;
  Device& d = *device;
  d.produceUntil(clock_.nowNs());
  if (!d.plugged) return -ENODEV;
  switch (request) {
    case VIDIOC_QUERYCAP: {
      auto* cap = static_cast<v4l2_capability*>(argument);
      std::memset(cap, 0, sizeof *cap);
      copyText(cap->driver, sizeof cap->driver, "uvcvideo");
      copyText(cap->card, sizeof cap->card, d.config.card);
      copyText(cap->bus_info, sizeof cap->bus_info, d.config.busInfo);
      cap->version = 0x060100;
      cap->device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
      cap->capabilities = cap->device_caps | V4L2_CAP_DEVICE_CAPS;
      return 0;
    }
    case VIDIOC_ENUM_FMT: {
      auto* desc = static_cast<v4l2_fmtdesc*>(argument);
      if (desc->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      std::vector<uint32_t> formats;
      for (const auto& mode : d.config.modes) {
        const uint32_t f = v4l2PixelFormat(mode.encoding);
        if (std::find(formats.begin(), formats.end(), f) == formats.end()) formats.push_back(f);
      }
      if (desc->index >= formats.size()) return -EINVAL;
      const uint32_t index = desc->index;
      std::memset(desc, 0, sizeof *desc);
      desc->index = index;
      desc->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      desc->pixelformat = formats[index];
      desc->flags = formats[index] == V4L2_PIX_FMT_MJPEG ? V4L2_FMT_FLAG_COMPRESSED : 0;
      copyText(desc->description, sizeof desc->description,
               formats[index] == V4L2_PIX_FMT_MJPEG ? "Motion-JPEG" : "YUYV 4:2:2");
      return 0;
    }
    case VIDIOC_ENUM_FRAMESIZES: {
      auto* size = static_cast<v4l2_frmsizeenum*>(argument);
      uint32_t n = 0;
      for (const auto& mode : d.config.modes) {
        if (v4l2PixelFormat(mode.encoding) != size->pixel_format) continue;
        if (n++ == size->index) {
          size->type = V4L2_FRMSIZE_TYPE_DISCRETE;
          size->discrete.width = static_cast<uint32_t>(mode.width);
          size->discrete.height = static_cast<uint32_t>(mode.height);
          return 0;
        }
      }
      return -EINVAL;
    }
    case VIDIOC_ENUM_FRAMEINTERVALS: {
      auto* interval = static_cast<v4l2_frmivalenum*>(argument);
      for (const auto& mode : d.config.modes) {
        if (v4l2PixelFormat(mode.encoding) != interval->pixel_format ||
            uint32_t(mode.width) != interval->width || uint32_t(mode.height) != interval->height) {
          continue;
        }
        if (interval->index >= mode.fps.size()) return -EINVAL;
        interval->type = V4L2_FRMIVAL_TYPE_DISCRETE;
        interval->discrete.numerator = 1;
        interval->discrete.denominator = static_cast<uint32_t>(mode.fps[interval->index]);
        return 0;
      }
      return -EINVAL;
    }
    case VIDIOC_G_FMT:
    case VIDIOC_S_FMT: {
      auto* format = static_cast<v4l2_format*>(argument);
      if (format->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      v4l2_pix_format& pix = format->fmt.pix;
      if (request == VIDIOC_S_FMT) {
        if (d.streaming || !d.buffers.empty()) return -EBUSY;
        // Like real drivers: never fail on an unsupported request, adjust it instead.
        const FakeV4l2Mode* best = &d.config.modes.front();
        for (const auto& mode : d.config.modes) {
          if (v4l2PixelFormat(mode.encoding) == pix.pixelformat) {
            best = &mode;
            if (uint32_t(mode.width) == pix.width && uint32_t(mode.height) == pix.height) break;
          }
        }
        d.pixelFormat = v4l2PixelFormat(best->encoding);
        d.width = best->width;
        d.height = best->height;
        d.fps = best->fps.front();
      }
      if (d.pixelFormat == 0) {
        const auto& mode = d.config.modes.front();
        d.pixelFormat = v4l2PixelFormat(mode.encoding);
        d.width = mode.width;
        d.height = mode.height;
        d.fps = mode.fps.front();
      }
      std::memset(&pix, 0, sizeof pix);
      pix.width = uint32_t(d.width);
      pix.height = uint32_t(d.height);
      pix.pixelformat = d.pixelFormat;
      pix.field = V4L2_FIELD_NONE;
      pix.bytesperline = d.pixelFormat == V4L2_PIX_FMT_YUYV ? uint32_t(d.width) * 2 : 0;
      pix.sizeimage = static_cast<uint32_t>(d.imageSize());
      pix.colorspace = V4L2_COLORSPACE_SRGB;
      return 0;
    }
    case VIDIOC_S_PARM: {
      auto* parameters = static_cast<v4l2_streamparm*>(argument);
      if (parameters->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      if (d.streaming) return -EBUSY;
      auto& tpf = parameters->parm.capture.timeperframe;
      const double wanted = tpf.numerator ? double(tpf.denominator) / tpf.numerator : 0;
      for (const auto& mode : d.config.modes) {
        if (v4l2PixelFormat(mode.encoding) != d.pixelFormat || mode.width != d.width ||
            mode.height != d.height) {
          continue;
        }
        int best = mode.fps.front();
        for (int rate : mode.fps) {
          if (std::abs(rate - wanted) < std::abs(best - wanted)) best = rate;
        }
        d.fps = best;
      }
      tpf.numerator = 1;
      tpf.denominator = static_cast<uint32_t>(d.fps);
      parameters->parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
      return 0;
    }
    case VIDIOC_REQBUFS: {
      auto* buffers = static_cast<v4l2_requestbuffers*>(argument);
      if (buffers->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffers->memory != V4L2_MEMORY_MMAP) {
        return -EINVAL;
      }
      if (d.streaming) return -EBUSY;
      for (const auto& buffer : d.buffers) {
        if (buffer.mapped) return -EBUSY;  // buffers still mapped cannot be freed
      }
      d.buffers.clear();
      d.queued.clear();
      d.done.clear();
      if (buffers->count == 0) return 0;
      if (d.pixelFormat == 0) return -EINVAL;
      buffers->count = std::clamp<uint32_t>(buffers->count, 2, 8);
      d.buffers.resize(buffers->count);
      for (uint32_t i = 0; i < buffers->count; ++i) {
        d.buffers[i].memory.assign(d.imageSize(), 0);
        d.buffers[i].offset = i * 0x100000u;
      }
      return 0;
    }
    case VIDIOC_QUERYBUF: {
      auto* buffer = static_cast<v4l2_buffer*>(argument);
      if (buffer->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer->index >= d.buffers.size()) {
        return -EINVAL;
      }
      const auto& b = d.buffers[buffer->index];
      buffer->memory = V4L2_MEMORY_MMAP;
      buffer->length = static_cast<uint32_t>(b.memory.size());
      buffer->m.offset = b.offset;
      buffer->flags = (b.mapped ? V4L2_BUF_FLAG_MAPPED : 0) | (b.queued ? V4L2_BUF_FLAG_QUEUED : 0);
      return 0;
    }
    case VIDIOC_QBUF: {
      auto* buffer = static_cast<v4l2_buffer*>(argument);
      if (buffer->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer->memory != V4L2_MEMORY_MMAP ||
          buffer->index >= d.buffers.size()) {
        return -EINVAL;
      }
      auto& b = d.buffers[buffer->index];
      if (b.queued || std::find(d.done.begin(), d.done.end(), buffer->index) != d.done.end()) {
        return -EINVAL;  // already owned by the driver
      }
      b.queued = true;
      d.queued.push_back(buffer->index);
      return 0;
    }
    case VIDIOC_DQBUF: {
      auto* buffer = static_cast<v4l2_buffer*>(argument);
      if (buffer->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer->memory != V4L2_MEMORY_MMAP) {
        return -EINVAL;
      }
      if (!d.streaming) return -EINVAL;
      if (d.done.empty()) return -EAGAIN;  // the descriptor is non-blocking
      const uint32_t index = d.done.front();
      d.done.pop_front();
      *buffer = d.buffers[index].done;
      return 0;
    }
    case VIDIOC_STREAMON: {
      if (*static_cast<int*>(argument) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      if (d.buffers.empty()) return -EINVAL;
      if (!d.streaming) {
        d.streaming = true;
        d.streamStartNs = clock_.nowNs();
        d.nextSequence = 0;
      }
      return 0;
    }
    case VIDIOC_STREAMOFF: {
      if (*static_cast<int*>(argument) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      d.streaming = false;
      // Every buffer returns to the application, dequeued.
      for (auto& b : d.buffers) b.queued = false;
      d.queued.clear();
      d.done.clear();
      return 0;
    }
    case VIDIOC_G_CTRL:
    case VIDIOC_S_CTRL: {
      auto* control = static_cast<v4l2_control*>(argument);
      Control* c = d.control(control->id);
      if (!c) return -EINVAL;
      if (request == VIDIOC_G_CTRL) {
        control->value = c->value;
        return 0;
      }
      if (control->value < c->minimum || control->value > c->maximum) return -ERANGE;
      if (d.config.rejectedControls.count(control->id)) return -EIO;
      // UVC refuses manual values while the automatic mode owns them.
      if (control->id == V4L2_CID_EXPOSURE_ABSOLUTE &&
          d.control(V4L2_CID_EXPOSURE_AUTO)->value != V4L2_EXPOSURE_MANUAL) {
        return -EACCES;
      }
      if (control->id == V4L2_CID_WHITE_BALANCE_TEMPERATURE &&
          d.control(V4L2_CID_AUTO_WHITE_BALANCE)->value != 0) {
        return -EACCES;
      }
      if (control->id == V4L2_CID_EXPOSURE_AUTO && control->value != V4L2_EXPOSURE_MANUAL &&
          control->value != V4L2_EXPOSURE_APERTURE_PRIORITY) {
        return -EINVAL;  // UVC webcams offer manual and aperture priority only
      }
      c->value = control->value;
      return 0;
    }
    default:
      return -ENOTTY;
  }
}

void* FakeV4l2System::mmap(size_t length, int, int, int fd, int64_t offset, int& error) {
  Device* device = deviceOf(fd, error);
  if (!device) return nullptr;
  for (auto& buffer : device->buffers) {
    if (buffer.offset == offset && length <= buffer.memory.size()) {
      if (!buffer.mapped) ++mappedCount_;
      buffer.mapped = true;
      error = 0;
      return buffer.memory.data();
    }
  }
  error = -EINVAL;
  return nullptr;
}

int FakeV4l2System::munmap(void* address, size_t) {
  // Mappings outlive an unplug, so look in every device, dead ones too.
  for (auto& [fd, device] : descriptors_) {
    for (auto& buffer : device->buffers) {
      if (buffer.memory.data() == address && buffer.mapped) {
        buffer.mapped = false;
        --mappedCount_;
        return 0;
      }
    }
  }
  for (auto& [path, device] : devices_) {
    for (auto& buffer : device->buffers) {
      if (buffer.memory.data() == address && buffer.mapped) {
        buffer.mapped = false;
        --mappedCount_;
        return 0;
      }
    }
  }
  return -EINVAL;
}

int FakeV4l2System::poll(int fd, short events, int timeoutMs, short& revents) {
  revents = 0;
  auto it = descriptors_.find(fd);
  if (it == descriptors_.end()) {
    revents = POLLNVAL;
    return 1;
  }
  Device& d = *it->second;
  const int64_t deadline = clock_.nowNs() + int64_t{std::max(timeoutMs, 0)} * 1000000;
  for (;;) {
    d.produceUntil(clock_.nowNs());
    if (!d.plugged || !d.streaming) {
      revents = POLLERR;
      return 1;
    }
    if (!d.done.empty()) {
      revents = static_cast<short>(events & (POLLIN | POLLRDNORM));
      return 1;
    }
    const int64_t next = d.frameTimeNs(d.nextSequence);
    if (next > deadline) {
      clock_.sleepUntilNs(deadline);
      return 0;
    }
    clock_.sleepUntilNs(next);
  }
}

std::string FakeV4l2System::usbSerial(const std::string& devicePath) {
  auto it = devices_.find(devicePath);
  return it == devices_.end() ? "" : it->second->config.serial;
}

std::vector<std::string> FakeV4l2System::videoNodes() {
  std::vector<std::string> nodes;
  for (const auto& [path, device] : devices_) {
    if (device->plugged) nodes.push_back(path);
  }
  return nodes;
}

}  // namespace rig::drivers
