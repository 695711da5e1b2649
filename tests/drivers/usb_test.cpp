// The libusb bus on this machine's real USB stack: skips where there is no USB access, and the
// Gear 360 part skips unless a camera is attached.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>

#include "drivers/gear360/gear360_camera.h"
#include "drivers/gear360/protocol.h"
#include "drivers/usb/libusb_bus.h"

namespace rig::drivers {
namespace {

TEST(LibusbBus, OpensEnumeratesAndClosesCleanly) {
  auto bus = makeLibusbBus();
  const int opened = bus->open();
  if (opened != 0)
    GTEST_SKIP() << "no USB access here (libusb_init: " << std::strerror(-opened) << ")";
  // Root hubs (Linux Foundation, 1d6b) exist wherever there is a USB controller.
  for (const UsbDeviceInfo& device : bus->devices(0x1d6b, 0)) {
    EXPECT_EQ(device.vendorId, 0x1d6b);
    EXPECT_EQ(device.portPath.rfind(std::to_string(device.busNumber), 0), 0u) << device.portPath;
  }
  const int handle = bus->addHotplug(gear360::kVendorId, 0, [](const UsbDeviceInfo&, bool) {});
  EXPECT_TRUE(handle >= 0 || handle == -ENOTSUP) << handle;
  if (handle >= 0) bus->removeHotplug(handle);
  int error = 0;
  EXPECT_EQ(bus->openDevice("99-9.9", 0, error), nullptr);
  EXPECT_EQ(error, -ENODEV);
  bus->close();
  bus->close();  // twice is fine
}

TEST(LibusbBus, RealGear360StreamsWhenAttached) {
  auto bus = makeLibusbBus();
  if (bus->open() != 0) GTEST_SKIP() << "no USB access here";
  if (bus->devices(gear360::kVendorId, gear360::kMtpProductId).empty() &&
      bus->devices(gear360::kVendorId, gear360::kVr360ProductId).empty()) {
    GTEST_SKIP() << "no Gear 360 (04e8:6860 or 04e8:a50c) attached";
  }
  Gear360Camera camera(*bus, {});
  ASSERT_EQ(camera.open(), 0);
  ASSERT_EQ(camera.configure({FrameEncoding::Hevc, 1920, 960, 30}), 0);
  ASSERT_EQ(camera.start(), 0);
  Frame frame;
  ASSERT_EQ(camera.nextFrame(frame, 5000), 0);
  EXPECT_FALSE(frame.encoded.empty());
}

}  // namespace
}  // namespace rig::drivers
