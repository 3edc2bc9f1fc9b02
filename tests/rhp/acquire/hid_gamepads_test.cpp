#include "rhp/acquire/hid_gamepads.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

namespace rhp::acquire {
namespace {

// This machine has no gamepad (and maybe no /dev/hidraw*): the devices side
// must find nothing, quietly, however often it is polled.
TEST(HidGamepads, CreateAndPollWithNoDevicesFindsNothing) {
  Expected<HidGamepads> pads = HidGamepads::create();
  ASSERT_TRUE(pads.ok()) << pads.error().message;
  std::vector<PadEvent> events;
  for (std::int64_t t = 0; t <= 3 * HidGamepads::kRescanIntervalUs; t += HidGamepads::kRescanIntervalUs / 2) {
    pads->poll(t, events);
  }
  if (pads->open_count() == 0) {  // a real pad plugged into the test machine would be found, and that is fine
    EXPECT_TRUE(events.empty());
    EXPECT_EQ(pads->active(), nullptr);
    EXPECT_EQ(pads->active_name(), "");
    EXPECT_EQ(pads->active_id(), 0u);
  }
}

TEST(HidGamepads, TwoInstancesAndAMoveAreFine) {
  Expected<HidGamepads> a = HidGamepads::create();
  ASSERT_TRUE(a.ok());
  HidGamepads moved = std::move(a).value();
  std::vector<PadEvent> events;
  moved.poll(0, events);
  Expected<HidGamepads> b = HidGamepads::create();
  ASSERT_TRUE(b.ok());
  b->poll(0, events);
  SUCCEED();
}

TEST(HidGamepads, DescriptorPathComesFromTheHidrawNode) {
  EXPECT_EQ(hidraw_descriptor_path("/dev/hidraw3"), "/sys/class/hidraw/hidraw3/device/report_descriptor");
  EXPECT_EQ(hidraw_descriptor_path("/dev/hidraw12"), "/sys/class/hidraw/hidraw12/device/report_descriptor");
  EXPECT_EQ(hidraw_descriptor_path("/dev/hidraw"), "");
  EXPECT_EQ(hidraw_descriptor_path("/dev/hidraw1/../../etc"), "");
  EXPECT_EQ(hidraw_descriptor_path("1-2:1.0"), "");
}

TEST(HidGamepads, LinuxBusNumbersForTheGuid) {
  EXPECT_EQ(linux_bus_of_hidapi(1), 0x03);  // HID_API_BUS_USB
  EXPECT_EQ(linux_bus_of_hidapi(2), 0x05);  // HID_API_BUS_BLUETOOTH
  EXPECT_EQ(linux_bus_of_hidapi(0), 0);
}

}  // namespace
}  // namespace rhp::acquire
