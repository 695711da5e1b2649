// The real camera a selector names: Gear 360 with its USB bus, or a V4L2 node.
#include "drivers/live_camera.h"

#include <utility>

#include "drivers/gear360/gear360_camera.h"
#include "drivers/gear360/hevc_decoder.h"
#include "drivers/usb/libusb_bus.h"
#include "drivers/v4l2/v4l2_camera.h"

namespace rig::drivers {
namespace {

// A Gear 360 with the USB bus it needs (one libusb context per camera), as one Camera.
class OwnedGear360 final : public Camera {
 public:
  OwnedGear360(std::unique_ptr<UsbBus> bus, Gear360Config config) : bus_(std::move(bus)) {
    int error = 0;
    camera_ = std::make_unique<Gear360Camera>(*bus_, std::move(config), makeHevcDecoder(error));
  }
  ~OwnedGear360() override {
    camera_.reset();  // the camera releases its interface before the bus goes
    bus_->close();
  }
  int open() override {
    if (int e = bus_->open()) return e;
    return camera_->open();
  }
  void close() override { camera_->close(); }
  CameraIdentity identity() const override { return camera_->identity(); }
  std::vector<CameraMode> modes() override { return camera_->modes(); }
  int configure(const CameraMode& mode) override { return camera_->configure(mode); }
  int start() override { return camera_->start(); }
  int stop() override { return camera_->stop(); }
  int nextFrame(Frame& frame, int timeoutMs) override {
    return camera_->nextFrame(frame, timeoutMs);
  }
  int setControls(const CameraControls& c) override { return camera_->setControls(c); }
  int getControls(CameraControls& c) override { return camera_->getControls(c); }
  bool pollEvent(CameraEvent& event) override { return camera_->pollEvent(event); }

 private:
  std::unique_ptr<UsbBus> bus_;
  std::unique_ptr<Gear360Camera> camera_;
};

}  // namespace

std::unique_ptr<Camera> makeLiveCamera(const CameraSelector& selector, std::string& error) {
  if (selector.driver == "gear360") {
    Gear360Config config;
    config.serial = selector.serial;
    config.portPath = selector.busPath;
    return std::make_unique<OwnedGear360>(makeLibusbBus(), config);
  }
  auto& system = realV4l2System();
  if (!selector.node.empty()) return std::make_unique<V4l2Camera>(selector.node, system);
  // By serial or bus path: the node whose identity matches.
  for (const std::string& node : system.videoNodes()) {
    V4l2Camera probe(node, system);
    if (probe.open() != 0) continue;
    const bool match = selects(selector, probe.identity());
    probe.close();
    if (match) return std::make_unique<V4l2Camera>(node, system);
  }
  error = "no attached V4L2 camera has that identity (see rig cameras)";
  return nullptr;
}

}  // namespace rig::drivers
