// The Samsung Gear 360 (2017) as a camera: finds it on the USB bus, switches it from MTP to
// its VR360 mode, sets the stream profile over the command channel and demuxes the stream.
#pragma once

#include <deque>
#include <memory>
#include <string>

#include "drivers/camera.h"
#include "drivers/clock.h"
#include "drivers/gear360/chunk_demuxer.h"
#include "drivers/gear360/video_decoder.h"
#include "drivers/usb_bus.h"

namespace rig::drivers {

struct Gear360Config {
  // Which camera: by port path ("1-1.2") or serial; both empty = the first one found.
  std::string portPath;
  std::string serial;
  int lensMode = 0;  // 0 dual, 1 front, 2 rear
  int commandTimeoutMs = 2000;
  int modeSwitchTimeoutMs = 10000;  // to re-enumerate as 04e8:a50c
  // The unit of the 8-byte video prefix, if it is a timestamp (unverified; 1000 = us).
  int64_t prefixUnitNs = 1000;
};

class Gear360Camera final : public Camera {
 public:
  // `decoder` may be null: frames then carry the HEVC bytes and no image.
  Gear360Camera(UsbBus& bus, Gear360Config config, std::unique_ptr<VideoDecoder> decoder = nullptr,
                Clock& clock = monotonicClock());
  ~Gear360Camera() override;

  int open() override;
  void close() override;
  CameraIdentity identity() const override;
  std::vector<CameraMode> modes() override;
  int configure(const CameraMode& mode) override;
  int start() override;
  // No stop command is known: streaming is ended by releasing the device (close()).
  int stop() override;
  int nextFrame(Frame& frame, int timeoutMs) override;
  // No control commands are known for this camera: -EINVAL.
  int setControls(const CameraControls& controls) override;
  int getControls(CameraControls& controls) override;
  bool pollEvent(CameraEvent& event) override;

  // Sends one CCTRL command and waits for its framed reply; the reply text is returned.
  int command(const std::string& text, std::string& reply);
  const DemuxerStats& demuxerStats() const { return demuxer_.stats(); }

 private:
  int findDevice(UsbDeviceInfo& found);
  int switchToVr360(const UsbDeviceInfo& device);
  int waitForVr360(const std::string& portPath);
  int lost(int error, const std::string& what);
  void pushEvent(CameraEvent::Kind kind);

  UsbBus& bus_;
  Gear360Config config_;
  std::unique_ptr<VideoDecoder> decoder_;
  Clock& clock_;
  std::unique_ptr<UsbTransport> transport_;
  UsbDeviceInfo device_;
  bool streaming_ = false;
  bool lost_ = false;
  bool everOpened_ = false;
  ChunkDemuxer demuxer_;
  std::deque<StreamChunk> pending_;
  std::deque<Frame> decoded_;
  uint64_t sequence_ = 0;
  std::vector<uint8_t> readBuffer_;
  std::deque<CameraEvent> events_;
};

}  // namespace rig::drivers
