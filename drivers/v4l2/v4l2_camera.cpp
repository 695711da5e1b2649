// V4l2Camera: the V4L2 capture sequence (QUERYCAP, ENUM_*, S_FMT, REQBUFS/QUERYBUF/mmap/QBUF,
// STREAMON, poll + DQBUF) and the UVC exposure / gain / white-balance controls.
#include "drivers/v4l2/v4l2_camera.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/clock.h"
#include "drivers/log.h"

namespace rig::drivers {
namespace {

std::string fixedText(const uint8_t* text, size_t size) {
  return std::string(reinterpret_cast<const char*>(text),
                     strnlen(reinterpret_cast<const char*>(text), size));
}

}  // namespace

uint32_t v4l2PixelFormat(FrameEncoding encoding) {
  switch (encoding) {
    case FrameEncoding::Mjpeg:
      return V4L2_PIX_FMT_MJPEG;
    case FrameEncoding::Jpeg:
      return V4L2_PIX_FMT_JPEG;
    case FrameEncoding::Yuyv:
      return V4L2_PIX_FMT_YUYV;
    default:
      return 0;
  }
}

FrameEncoding encodingFromV4l2(uint32_t pixelFormat) {
  switch (pixelFormat) {
    case V4L2_PIX_FMT_MJPEG:
      return FrameEncoding::Mjpeg;
    case V4L2_PIX_FMT_JPEG:
      return FrameEncoding::Jpeg;
    case V4L2_PIX_FMT_YUYV:
      return FrameEncoding::Yuyv;
    default:
      return FrameEncoding::None;
  }
}

V4l2Camera::V4l2Camera(std::string devicePath, V4l2System& system, Clock& clock)
    : path_(std::move(devicePath)), system_(system), clock_(clock) {
  identity_.driver = "v4l2";
  identity_.node = path_;
}

V4l2Camera::~V4l2Camera() {
  close();
}

void V4l2Camera::pushEvent(CameraEvent::Kind kind, uint64_t count) {
  events_.push_back({kind, clock_.nowNs(), count});
}

int V4l2Camera::xioctl(unsigned long request, void* argument, const char* what) {
  const int result = system_.ioctl(fd_, request, argument);
  // uvcvideo also answers EIO when the camera's firmware rejects a control request (a UVC
  // request error; before Linux 5.9 any failed control query): the device is still there, so
  // only ENODEV, or EIO on the streaming calls, means it is gone.
  const bool controlRequest = request == VIDIOC_S_CTRL || request == VIDIOC_G_CTRL ||
                              request == VIDIOC_QUERYCTRL || request == VIDIOC_S_EXT_CTRLS ||
                              request == VIDIOC_G_EXT_CTRLS;
  if (result == -ENODEV || (result == -EIO && !controlRequest)) return deviceLost(result, what);
  return result;
}

int V4l2Camera::deviceLost(int error, const char* what) {
  if (!lost_) {
    logError(errorText(path_ + ": " + what + " failed, device lost", error));
    pushEvent(CameraEvent::Kind::Unplugged);
  }
  lost_ = true;
  return -ENODEV;
}

int V4l2Camera::open() {
  if (fd_ >= 0) return 0;
  const int fd = system_.open(path_, O_RDWR | O_NONBLOCK);
  if (fd < 0) return fd;
  fd_ = fd;
  v4l2_capability capability{};
  int result = system_.ioctl(fd_, VIDIOC_QUERYCAP, &capability);
  if (result < 0) {
    logError(errorText(path_ + ": VIDIOC_QUERYCAP", result));
    close();
    return result;
  }
  const uint32_t caps = (capability.capabilities & V4L2_CAP_DEVICE_CAPS) ? capability.device_caps
                                                                         : capability.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) {
    logError(path_ + ": not a streaming video capture device (" +
             fixedText(capability.card, sizeof capability.card) + ")");
    close();
    return -ENOTSUP;
  }
  identity_.name = fixedText(capability.card, sizeof capability.card);
  identity_.busPath = fixedText(capability.bus_info, sizeof capability.bus_info);
  identity_.serial = system_.usbSerial(path_);
  if (lost_) pushEvent(CameraEvent::Kind::Replugged);
  lost_ = false;
  lastSequence_.reset();
  return 0;
}

void V4l2Camera::close() {
  if (fd_ < 0) return;
  teardownStreaming();
  system_.close(fd_);
  fd_ = -1;
}

CameraIdentity V4l2Camera::identity() const {
  return identity_;
}

std::vector<CameraMode> V4l2Camera::modes() {
  std::vector<CameraMode> modes;
  if (fd_ < 0) return modes;
  for (uint32_t f = 0;; ++f) {
    v4l2_fmtdesc format{};
    format.index = f;
    format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(VIDIOC_ENUM_FMT, &format, "VIDIOC_ENUM_FMT") < 0) break;
    const FrameEncoding encoding = encodingFromV4l2(format.pixelformat);
    if (encoding == FrameEncoding::None) continue;
    for (uint32_t s = 0;; ++s) {
      v4l2_frmsizeenum size{};
      size.index = s;
      size.pixel_format = format.pixelformat;
      if (xioctl(VIDIOC_ENUM_FRAMESIZES, &size, "VIDIOC_ENUM_FRAMESIZES") < 0) break;
      if (size.type != V4L2_FRMSIZE_TYPE_DISCRETE) break;  // UVC sizes are discrete
      const int width = static_cast<int>(size.discrete.width);
      const int height = static_cast<int>(size.discrete.height);
      bool anyRate = false;
      for (uint32_t i = 0;; ++i) {
        v4l2_frmivalenum interval{};
        interval.index = i;
        interval.pixel_format = format.pixelformat;
        interval.width = size.discrete.width;
        interval.height = size.discrete.height;
        if (xioctl(VIDIOC_ENUM_FRAMEINTERVALS, &interval, "VIDIOC_ENUM_FRAMEINTERVALS") < 0) break;
        if (interval.type != V4L2_FRMIVAL_TYPE_DISCRETE || interval.discrete.numerator == 0) break;
        modes.push_back({encoding, width, height,
                         double(interval.discrete.denominator) / interval.discrete.numerator});
        anyRate = true;
      }
      if (!anyRate) modes.push_back({encoding, width, height, 0});
    }
  }
  return modes;
}

int V4l2Camera::configure(const CameraMode& mode) {
  if (fd_ < 0) return lost_ ? -ENODEV : -EBADF;
  if (streaming_ || !buffers_.empty()) return -EBUSY;
  const uint32_t pixelFormat = v4l2PixelFormat(mode.encoding);
  if (!pixelFormat) return -EINVAL;
  v4l2_format format{};
  format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  format.fmt.pix.width = static_cast<uint32_t>(mode.width);
  format.fmt.pix.height = static_cast<uint32_t>(mode.height);
  format.fmt.pix.pixelformat = pixelFormat;
  format.fmt.pix.field = V4L2_FIELD_ANY;
  if (int e = xioctl(VIDIOC_S_FMT, &format, "VIDIOC_S_FMT")) {
    logError(errorText(path_ + ": VIDIOC_S_FMT", e));
    return e;
  }
  // The driver adjusts what it cannot do instead of failing; we want exactly this mode.
  if (format.fmt.pix.pixelformat != pixelFormat ||
      format.fmt.pix.width != static_cast<uint32_t>(mode.width) ||
      format.fmt.pix.height != static_cast<uint32_t>(mode.height)) {
    logError(path_ + ": mode " + std::to_string(mode.width) + "x" + std::to_string(mode.height) +
             " " + encodingName(mode.encoding) + " not supported (driver offered " +
             std::to_string(format.fmt.pix.width) + "x" + std::to_string(format.fmt.pix.height) +
             ")");
    return -EINVAL;
  }
  bytesPerLine_ = format.fmt.pix.bytesperline;
  mode_ = mode;
  if (mode.fps > 0) {
    v4l2_streamparm parameters{};
    parameters.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    parameters.parm.capture.timeperframe.numerator = 1000;
    parameters.parm.capture.timeperframe.denominator = static_cast<uint32_t>(mode.fps * 1000 + 0.5);
    const int e = xioctl(VIDIOC_S_PARM, &parameters, "VIDIOC_S_PARM");
    if (e == -ENODEV) return e;
    // A camera without frame-rate control streams at its one rate: not an error.
    if (e < 0 && e != -ENOTTY && e != -EINVAL) {
      logWarning(errorText(path_ + ": VIDIOC_S_PARM", e));
    }
  }
  return 0;
}

int V4l2Camera::start() {
  if (fd_ < 0) return lost_ ? -ENODEV : -EBADF;
  if (streaming_) return 0;
  if (mode_.encoding == FrameEncoding::None) return -EINVAL;  // configure() first
  v4l2_requestbuffers request{};
  request.count = kBufferCount;
  request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  request.memory = V4L2_MEMORY_MMAP;
  if (int e = xioctl(VIDIOC_REQBUFS, &request, "VIDIOC_REQBUFS")) {
    logError(errorText(path_ + ": VIDIOC_REQBUFS", e));
    return e;
  }
  if (request.count < 2) {
    logError(path_ + ": only " + std::to_string(request.count) + " buffer(s) granted");
    teardownStreaming();
    return -ENOMEM;
  }
  buffers_.resize(request.count);
  for (uint32_t i = 0; i < request.count; ++i) {
    v4l2_buffer buffer{};
    buffer.index = i;
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    int e = xioctl(VIDIOC_QUERYBUF, &buffer, "VIDIOC_QUERYBUF");
    if (e == 0) {
      buffers_[i].address =
          system_.mmap(buffer.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buffer.m.offset, e);
      if (buffers_[i].address) buffers_[i].length = buffer.length;
    }
    if (e == 0) e = xioctl(VIDIOC_QBUF, &buffer, "VIDIOC_QBUF");
    if (e < 0) {
      logError(errorText(path_ + ": setting up buffer " + std::to_string(i), e));
      teardownStreaming();
      return e;
    }
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (int e = xioctl(VIDIOC_STREAMON, &type, "VIDIOC_STREAMON")) {
    logError(errorText(path_ + ": VIDIOC_STREAMON", e));
    teardownStreaming();
    return e;
  }
  streaming_ = true;
  lastSequence_.reset();
  return 0;
}

void V4l2Camera::teardownStreaming() {
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    system_.ioctl(fd_, VIDIOC_STREAMOFF, &type);
    streaming_ = false;
  }
  for (MappedBuffer& buffer : buffers_) {
    if (buffer.address) system_.munmap(buffer.address, buffer.length);
  }
  if (!buffers_.empty()) {
    // Buffers can only be freed once unmapped; a vanished device frees them itself.
    v4l2_requestbuffers request{};
    request.count = 0;
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    system_.ioctl(fd_, VIDIOC_REQBUFS, &request);
  }
  buffers_.clear();
}

int V4l2Camera::stop() {
  if (fd_ < 0) return 0;
  teardownStreaming();
  return 0;
}

int V4l2Camera::decode(const MappedBuffer& buffer, uint32_t bytesUsed, Frame& frame) {
  const auto* data = static_cast<const uint8_t*>(buffer.address);
  const size_t used = std::min<size_t>(bytesUsed, buffer.length);
  frame.encoding = mode_.encoding;
  if (mode_.encoding == FrameEncoding::Yuyv) {
    const size_t stride = bytesPerLine_ ? bytesPerLine_ : size_t(mode_.width) * 2;
    if (used < stride * size_t(mode_.height)) return -EBADMSG;
    try {
      const cv::Mat yuyv(mode_.height, mode_.width, CV_8UC2, const_cast<uint8_t*>(data), stride);
      cv::cvtColor(yuyv, frame.image, cv::COLOR_YUV2RGB_YUYV);
    } catch (const cv::Exception&) {
      return -EBADMSG;
    }
    return 0;
  }
  frame.encoded.assign(data, data + used);
  try {
    const cv::Mat bgr = cv::imdecode(
        cv::Mat(1, static_cast<int>(used), CV_8UC1, const_cast<uint8_t*>(data)), cv::IMREAD_COLOR);
    if (bgr.empty() || bgr.cols != mode_.width || bgr.rows != mode_.height) return -EBADMSG;
    cv::cvtColor(bgr, frame.image, cv::COLOR_BGR2RGB);
  } catch (const cv::Exception&) {
    return -EBADMSG;
  }
  return 0;
}

int V4l2Camera::nextFrame(Frame& frame, int timeoutMs) {
  if (lost_) return -ENODEV;
  if (fd_ < 0 || !streaming_) return -EBADF;
  const int64_t deadline = clock_.nowNs() + int64_t{std::max(timeoutMs, 0)} * 1000000;
  for (;;) {
    v4l2_buffer buffer{};
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    const int result = xioctl(VIDIOC_DQBUF, &buffer, "VIDIOC_DQBUF");
    if (result == -EAGAIN) {
      const int64_t left = deadline - clock_.nowNs();
      short revents = 0;
      const int ready = system_.poll(
          fd_, POLLIN, static_cast<int>(std::max<int64_t>(left, 0) / 1000000), revents);
      if (ready < 0) return ready == -ENODEV ? deviceLost(ready, "poll") : ready;
      if (ready == 0) return -EAGAIN;
      // A disconnected device wakes poll with POLLERR; DQBUF then says what happened.
      if ((revents & (POLLERR | POLLHUP)) && !(revents & POLLIN)) {
        v4l2_buffer probe{};
        probe.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        probe.memory = V4L2_MEMORY_MMAP;
        const int e = xioctl(VIDIOC_DQBUF, &probe, "VIDIOC_DQBUF");
        if (e == 0) {
          buffer = probe;
        } else {
          return e == -ENODEV ? e : deviceLost(-EIO, "poll (POLLERR)");
        }
      } else {
        continue;
      }
    } else if (result < 0) {
      logError(errorText(path_ + ": VIDIOC_DQBUF", result));
      return result;
    }
    if (buffer.index >= buffers_.size()) {
      logError(path_ + ": VIDIOC_DQBUF returned buffer " + std::to_string(buffer.index));
      return -EIO;
    }
    frame = Frame{};
    frame.sequence = buffer.sequence;
    const bool monotonic =
        (buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    frame.monotonicNs = monotonic ? int64_t{buffer.timestamp.tv_sec} * 1000000000 +
                                        int64_t{buffer.timestamp.tv_usec} * 1000
                                  : clock_.nowNs();
    int status = (buffer.flags & V4L2_BUF_FLAG_ERROR)
                     ? -EBADMSG
                     : decode(buffers_[buffer.index], buffer.bytesused, frame);
    // Give the buffer back before anything else, so the device never runs dry because of us.
    if (int e = xioctl(VIDIOC_QBUF, &buffer, "VIDIOC_QBUF")) {
      logError(errorText(path_ + ": VIDIOC_QBUF", e));
      return e;
    }
    if (lastSequence_ && buffer.sequence > *lastSequence_ + 1) {
      pushEvent(CameraEvent::Kind::FramesDropped, buffer.sequence - *lastSequence_ - 1);
    }
    lastSequence_ = buffer.sequence;
    if (status == -EBADMSG) pushEvent(CameraEvent::Kind::CorruptFrame);
    return status;
  }
}

namespace {

struct ControlWrite {
  uint32_t id;
  int value;
  const char* name;
};

}  // namespace

int V4l2Camera::setControls(const CameraControls& controls) {
  if (fd_ < 0) return lost_ ? -ENODEV : -EBADF;
  // Automatic modes are switched off before the manual values they would otherwise lock.
  std::vector<ControlWrite> writes;
  if (controls.autoExposure) {
    writes.push_back(
        {V4L2_CID_EXPOSURE_AUTO,
         *controls.autoExposure ? V4L2_EXPOSURE_APERTURE_PRIORITY : V4L2_EXPOSURE_MANUAL,
         "exposure_auto"});
  }
  if (controls.exposureTime100us) {
    writes.push_back(
        {V4L2_CID_EXPOSURE_ABSOLUTE, *controls.exposureTime100us, "exposure_absolute"});
  }
  if (controls.gain) writes.push_back({V4L2_CID_GAIN, *controls.gain, "gain"});
  if (controls.autoWhiteBalance) {
    writes.push_back({V4L2_CID_AUTO_WHITE_BALANCE, *controls.autoWhiteBalance ? 1 : 0,
                      "white_balance_automatic"});
  }
  if (controls.whiteBalanceKelvin) {
    writes.push_back({V4L2_CID_WHITE_BALANCE_TEMPERATURE, *controls.whiteBalanceKelvin,
                      "white_balance_temperature"});
  }
  for (const ControlWrite& write : writes) {
    v4l2_control control{};
    control.id = write.id;
    control.value = write.value;
    if (int e = xioctl(VIDIOC_S_CTRL, &control, "VIDIOC_S_CTRL")) {
      logError(
          errorText(path_ + ": setting " + write.name + " to " + std::to_string(write.value), e));
      return e;
    }
  }
  return 0;
}

int V4l2Camera::getControls(CameraControls& controls) {
  if (fd_ < 0) return lost_ ? -ENODEV : -EBADF;
  controls = CameraControls{};
  auto read = [&](uint32_t id, int& value) {
    v4l2_control control{};
    control.id = id;
    const int e = xioctl(VIDIOC_G_CTRL, &control, "VIDIOC_G_CTRL");
    value = control.value;
    return e;
  };
  int value = 0;
  // A control the camera lacks (-EINVAL) stays unset.
  int e = read(V4L2_CID_EXPOSURE_AUTO, value);
  if (e == 0)
    controls.autoExposure = value != V4L2_EXPOSURE_MANUAL;
  else if (e == -ENODEV)
    return e;
  if ((e = read(V4L2_CID_EXPOSURE_ABSOLUTE, value)) == 0)
    controls.exposureTime100us = value;
  else if (e == -ENODEV)
    return e;
  if ((e = read(V4L2_CID_GAIN, value)) == 0)
    controls.gain = value;
  else if (e == -ENODEV)
    return e;
  if ((e = read(V4L2_CID_AUTO_WHITE_BALANCE, value)) == 0)
    controls.autoWhiteBalance = value != 0;
  else if (e == -ENODEV)
    return e;
  if ((e = read(V4L2_CID_WHITE_BALANCE_TEMPERATURE, value)) == 0)
    controls.whiteBalanceKelvin = value;
  else if (e == -ENODEV)
    return e;
  return 0;
}

bool V4l2Camera::pollEvent(CameraEvent& event) {
  if (events_.empty()) return false;
  event = events_.front();
  events_.pop_front();
  return true;
}

}  // namespace rig::drivers
