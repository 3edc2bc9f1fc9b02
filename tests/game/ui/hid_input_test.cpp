#include "game/ui/hid_input.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "rhp/acquire/gamepad.h"
#include "tests/rhp/acquire/hid_test_descriptors.h"

namespace game::ui {
namespace {

using rhp::symbol::Side;
using rhp::symbol::Symbol;
using ::testing::ElementsAre;
using ::testing::IsEmpty;
namespace acq = rhp::acquire;

// The generic DirectInput pad, decoded as the hardware would be; the mapper
// then sees exactly what HidInput::poll would feed it.
class HidPadToSymbols : public ::testing::Test {
 protected:
  void SetUp() override {
    rhp::Expected<acq::HidReportLayout> l = acq::parse_hid_descriptor(acq::testing::kDirectInputPad, "test");
    ASSERT_TRUE(l.ok());
    rhp::Expected<acq::PadDecoder> d = acq::PadDecoder::create(*l, nullptr, "test pad");
    ASSERT_TRUE(d.ok());
    decoder_.emplace(std::move(d).value());
    rhp::Expected<InputMapper> m = InputMapper::create();
    ASSERT_TRUE(m.ok());
    mapper_.emplace(std::move(m).value());
    mapper_->set_room(4, 0);
    mapper_->set_aim_targets({{1, 0.0f}, {2, 90.0f}, {3, 180.0f}});
  }

  // [X][Y][Z][Rz][hat | buttons 1-4 << 4][buttons 5-12]; hat 15 = centred.
  std::vector<Symbol> report(std::uint8_t x, std::uint8_t y, std::uint8_t hat, std::uint16_t buttons) {
    const std::vector<std::uint8_t> r = {x,
                                         y,
                                         128,
                                         128,
                                         static_cast<std::uint8_t>((hat & 0xF) | ((buttons & 0xF) << 4)),
                                         static_cast<std::uint8_t>(buttons >> 4)};
    acq::StandardPad pad;
    const rhp::Status st = decoder_->decode(r, pad);
    EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().message);
    std::vector<Symbol> out;
    mapper_->on_gamepad(to_gamepad_state(pad), out);
    return out;
  }
  static std::uint16_t button(int usage) { return static_cast<std::uint16_t>(1u << (usage - 1)); }

  std::optional<acq::PadDecoder> decoder_;
  std::optional<InputMapper> mapper_;
};

TEST_F(HidPadToSymbols, StickAimsAndButtonOnePoints) {
  // Stick full right aims at participant 1 (0 degrees); button 1 is A: point.
  EXPECT_THAT(report(255, 128, 15, button(1)), ElementsAre(Symbol::pointing_at(1)));
  // Stick up (Y 0 is up) moves the point to participant 2.
  EXPECT_THAT(report(128, 0, 15, button(1)),
              ElementsAre(Symbol::pointing_at(1).released(), Symbol::pointing_at(2)));
  EXPECT_THAT(report(128, 128, 15, 0), ElementsAre(Symbol::pointing_at(2).released()));
}

TEST_F(HidPadToSymbols, FaceButtonsAreHandsUpRaiseHandAndHeadTurn) {
  EXPECT_THAT(report(128, 128, 15, button(4)), ElementsAre(Symbol::hands_up()));  // Y
  EXPECT_THAT(report(128, 128, 15, 0), ElementsAre(Symbol::hands_up().released()));
  EXPECT_THAT(report(128, 128, 15, button(3)), ElementsAre(Symbol::raise_hand(Side::right)));  // X
  EXPECT_THAT(report(128, 128, 15, 0), ElementsAre(Symbol::raise_hand(Side::right).released()));
  EXPECT_THAT(report(0, 128, 15, button(2)), ElementsAre(Symbol::head_turn_to(3)));  // B, aimed left
}

TEST_F(HidPadToSymbols, BumpersAndHatSayTheWords) {
  EXPECT_THAT(report(128, 128, 15, button(5)), ElementsAre(Symbol::say(0)));                    // LB
  EXPECT_THAT(report(128, 128, 0, 0), ElementsAre(Symbol::say(0).released(), Symbol::say(1)));  // hat up
  EXPECT_THAT(report(128, 128, 2, button(6)),
              ElementsAre(Symbol::say(1).released(), Symbol::say(2)));  // RB and hat right: one say
  EXPECT_THAT(report(128, 128, 15, 0), ElementsAre(Symbol::say(2).released()));
}

TEST_F(HidPadToSymbols, DisconnectReleasesWhatThePadHeld) {
  EXPECT_THAT(report(128, 128, 15, button(4)), ElementsAre(Symbol::hands_up()));
  std::vector<Symbol> out;
  mapper_->on_gamepad_disconnected(out);
  EXPECT_THAT(out, ElementsAre(Symbol::hands_up().released()));
}

TEST(HidInput, PollsWithNoDevicesAndMakesNoSymbols) {
  rhp::Expected<InputMapper> m = InputMapper::create();
  ASSERT_TRUE(m.ok());
  InputMapper mapper = std::move(m).value();
  rhp::Expected<HidInput> hid = HidInput::create(mapper);
  ASSERT_TRUE(hid.ok()) << hid.error().message;
  std::vector<Symbol> out;
  std::vector<acq::PadEvent> events;
  hid->poll(0, out, &events);
  hid->poll(acq::HidGamepads::kRescanIntervalUs, out, &events);
  if (hid->gamepads().open_count() == 0) {  // no pad on the test machine
    EXPECT_THAT(out, IsEmpty());
    EXPECT_THAT(events, IsEmpty());
    EXPECT_EQ(hid->source(), "none");
  }
}

TEST(HidInput, StandardPadConvertsIndexForIndex) {
  acq::StandardPad p;
  p.buttons[acq::pad::kDpadLeft] = true;
  p.axes[acq::pad::kRightTrigger] = 0.5f;
  const GamepadState g = to_gamepad_state(p);
  EXPECT_TRUE(g.buttons[pad::kDpadLeft]);
  EXPECT_FLOAT_EQ(g.axes[pad::kRightTrigger], 0.5f);
  EXPECT_FLOAT_EQ(g.axes[pad::kLeftTrigger], -1.0f);
}

}  // namespace
}  // namespace game::ui
