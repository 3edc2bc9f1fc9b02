#include "rhp/acquire/gamepad.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "tests/rhp/acquire/hid_test_descriptors.h"

namespace rhp::acquire {
namespace {

using ::testing::HasSubstr;
using Bytes = std::vector<std::uint8_t>;

PadDecoder decoder_for(const Bytes& descriptor, const PadMapping* mapping = nullptr) {
  Expected<HidReportLayout> l = parse_hid_descriptor(descriptor, "test");
  EXPECT_TRUE(l.ok()) << (l.ok() ? "" : l.error().message);
  Expected<PadDecoder> d = PadDecoder::create(*l, mapping, "test pad");
  EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().message);
  return std::move(d).value();
}

StandardPad decode_ok(PadDecoder& d, const Bytes& report) {
  StandardPad p;
  const Status st = d.decode(report, p);
  EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().message);
  return p;
}

std::vector<int> pressed(const StandardPad& p) {
  std::vector<int> out;
  for (int i = 0; i < pad::kButtonCount; ++i) {
    if (p.buttons[static_cast<std::size_t>(i)]) out.push_back(i);
  }
  return out;
}

constexpr float kEps = 1e-4f;
constexpr float kCentre255 = 2.0f * 128.0f / 255.0f - 1.0f;  // 128 of 0..255

// [X][Y][Z][Rz][hat | buttons 1-4 << 4][buttons 5-12]
Bytes direct_input(std::uint8_t x, std::uint8_t y, std::uint8_t z, std::uint8_t rz, std::uint8_t hat,
                   std::uint16_t buttons) {
  return {x,
          y,
          z,
          rz,
          static_cast<std::uint8_t>((hat & 0xF) | ((buttons & 0xF) << 4)),
          static_cast<std::uint8_t>(buttons >> 4)};
}
std::uint16_t button(int usage) { return static_cast<std::uint16_t>(1u << (usage - 1)); }

TEST(PadDecoder, DirectInputPadSticksAndButtonsByTheGenericRule) {
  PadDecoder d = decoder_for(testing::kDirectInputPad);
  EXPECT_FALSE(d.has_mapping());
  const StandardPad p =
      decode_ok(d, direct_input(0, 255, 128, 255, 15, button(1) | button(4) | button(5) | button(11)));
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftX], -1.0f);
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftY], 1.0f);           // +1 down, as GLFW
  EXPECT_NEAR(p.axes[pad::kRightX], kCentre255, kEps);  // Z: no Rx/Ry, so the right stick
  EXPECT_FLOAT_EQ(p.axes[pad::kRightY], 1.0f);          // Rz
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftTrigger], -1.0f);    // no trigger: released
  EXPECT_FLOAT_EQ(p.axes[pad::kRightTrigger], -1.0f);
  EXPECT_EQ(pressed(p), (std::vector<int>{pad::kA, pad::kY, pad::kLeftBumper, pad::kGuide}));
}

TEST(PadDecoder, GenericButtonOrderIsABXYBumpersBackStartThumbsGuide) {
  PadDecoder d = decoder_for(testing::kDirectInputPad);
  const int expected[] = {pad::kA,          pad::kB,           pad::kX,    pad::kY,
                          pad::kLeftBumper, pad::kRightBumper, pad::kBack, pad::kStart,
                          pad::kLeftThumb,  pad::kRightThumb,  pad::kGuide};
  for (int usage = 1; usage <= 11; ++usage) {
    const StandardPad p = decode_ok(d, direct_input(128, 128, 128, 128, 15, button(usage)));
    EXPECT_EQ(pressed(p), std::vector<int>{expected[usage - 1]}) << "button usage " << usage;
  }
  EXPECT_TRUE(pressed(decode_ok(d, direct_input(128, 128, 128, 128, 15, button(12)))).empty());
}

TEST(PadDecoder, HatDirectionsBecomeTheDpad) {
  PadDecoder d = decoder_for(testing::kDirectInputPad);
  const std::vector<int> expected[] = {
      {pad::kDpadUp},    {pad::kDpadUp, pad::kDpadRight},
      {pad::kDpadRight}, {pad::kDpadRight, pad::kDpadDown},
      {pad::kDpadDown},  {pad::kDpadDown, pad::kDpadLeft},
      {pad::kDpadLeft},  {pad::kDpadUp, pad::kDpadLeft},
  };
  for (std::uint8_t hat = 0; hat < 8; ++hat) {
    EXPECT_EQ(pressed(decode_ok(d, direct_input(128, 128, 128, 128, hat, 0))), expected[hat])
        << "hat " << int{hat};
  }
  EXPECT_TRUE(pressed(decode_ok(d, direct_input(128, 128, 128, 128, 8, 0))).empty());   // out of range
  EXPECT_TRUE(pressed(decode_ok(d, direct_input(128, 128, 128, 128, 15, 0))).empty());  // null state
}

// DualShock 4 report 0x01: [1][LX][LY][RX][RY][hat|b1-4][b5-12][b13-14|counter][L2][R2][54 vendor]
Bytes ds4(std::uint8_t lx, std::uint8_t ly, std::uint8_t rx, std::uint8_t ry, std::uint8_t hat,
          std::uint16_t buttons, std::uint8_t l2, std::uint8_t r2) {
  Bytes r(64, 0);
  r[0] = 0x01;
  r[1] = lx;
  r[2] = ly;
  r[3] = rx;
  r[4] = ry;
  r[5] = static_cast<std::uint8_t>((hat & 0xF) | ((buttons & 0xF) << 4));
  r[6] = static_cast<std::uint8_t>(buttons >> 4);
  r[7] = static_cast<std::uint8_t>(((buttons >> 12) & 0x3) | (0x2A << 2));  // counter in the top bits
  r[8] = l2;
  r[9] = r2;
  return r;
}

// SDL's DualShock 4 line: for this backend a2 = Z (right X), a3 = Rx (L2),
// a4 = Ry (R2), a5 = Rz (right Y); b0 square, b1 cross, b2 circle, b3 triangle.
constexpr const char* kDs4Line =
    "030000004c050000c405000011010000,PS4 Controller,a:b1,b:b2,back:b8,dpdown:h0.4,dpleft:h0.8,dpright:h0.2,"
    "dpup:h0.1,guide:b12,leftshoulder:b4,leftstick:b10,lefttrigger:a3,leftx:a0,lefty:a1,rightshoulder:b5,"
    "rightstick:b11,righttrigger:a4,rightx:a2,righty:a5,start:b9,x:b0,y:b3,platform:Linux,";

TEST(PadDecoder, DualShock4GenericRuleTakesRxRyAsTheRightStick) {
  PadDecoder d = decoder_for(testing::kDualShock4);
  const StandardPad p = decode_ok(d, ds4(128, 128, 0, 255, 15, 0, 255, 0));
  // Rx/Ry exist, so the generic rule reads them as the right stick (an Xbox-style
  // pad); the DualShock needs its mapping line, next test.
  EXPECT_FLOAT_EQ(p.axes[pad::kRightX], 1.0f);        // L2 (Rx) fully pressed
  EXPECT_FLOAT_EQ(p.axes[pad::kRightY], -1.0f);       // R2 (Ry) released
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftTrigger], -1.0f);  // Z
  EXPECT_FLOAT_EQ(p.axes[pad::kRightTrigger], 1.0f);  // Rz
}

TEST(PadDecoder, GameControllerDbLineOverridesTheGenericRule) {
  Expected<std::vector<PadMapping>> db = parse_gamecontrollerdb(kDs4Line, "db");
  ASSERT_TRUE(db.ok()) << db.error().message;
  ASSERT_EQ(db->size(), 1u);
  PadDecoder d = decoder_for(testing::kDualShock4, &(*db)[0]);
  EXPECT_TRUE(d.has_mapping());
  // Cross (b1) and options (b9) held, hat down-left, right stick full left/up, L2 full.
  const StandardPad p = decode_ok(d, ds4(128, 0, 0, 0, 5, button(2) | button(10), 255, 0));
  EXPECT_NEAR(p.axes[pad::kLeftX], kCentre255, kEps);
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftY], -1.0f);
  EXPECT_FLOAT_EQ(p.axes[pad::kRightX], -1.0f);
  EXPECT_FLOAT_EQ(p.axes[pad::kRightY], -1.0f);
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftTrigger], 1.0f);
  EXPECT_FLOAT_EQ(p.axes[pad::kRightTrigger], -1.0f);
  EXPECT_EQ(pressed(p), (std::vector<int>{pad::kA, pad::kStart, pad::kDpadDown, pad::kDpadLeft}));
  // Square (b0) is X, triangle (b3) Y, PS (b12) guide, touchpad (b13) unmapped.
  EXPECT_EQ(pressed(decode_ok(
                d, ds4(128, 128, 128, 128, 15, button(1) | button(4) | button(13) | button(14), 0, 0))),
            (std::vector<int>{pad::kX, pad::kY, pad::kGuide}));
}

TEST(PadDecoder, SwitchProStyleSixteenBitSticks) {
  PadDecoder d = decoder_for(testing::kSwitchProStyle);
  // [0x3F][buttons 1-8][buttons 9-16][hat | pad][X lo][X hi][Y lo][Y hi][Rx lo][Rx hi][Ry lo][Ry hi]
  const StandardPad p =
      decode_ok(d, Bytes{0x3F, 0x02, 0x04, 0x02, 0xFF, 0xFF, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80});
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftX], 1.0f);
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftY], -1.0f);
  EXPECT_FLOAT_EQ(p.axes[pad::kRightX], -1.0f);
  EXPECT_NEAR(p.axes[pad::kRightY], 2.0f * 32768.0f / 65535.0f - 1.0f, kEps);
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftTrigger], -1.0f);  // no Z / Rz
  // Button 2 (B), button 11 (guide), hat right.
  EXPECT_EQ(pressed(p), (std::vector<int>{pad::kB, pad::kGuide, pad::kDpadRight}));
}

TEST(PadDecoder, ReportIdDeviceSignedAxesAndOneBasedHat) {
  PadDecoder d = decoder_for(testing::kReportIdJoystick);
  EXPECT_TRUE(d.uses_report_ids());
  // [2][X][Y][buttons][hat 1..8]: X -127, Y +127, button 3, hat 3 (right).
  StandardPad p = decode_ok(d, Bytes{0x02, 0x81, 0x7F, 0x04, 0x03});
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftX], -1.0f);
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftY], 1.0f);
  EXPECT_EQ(pressed(p), (std::vector<int>{pad::kX, pad::kDpadRight}));
  // The consumer report is declared but carries no pad control: accepted, pad unchanged.
  const StandardPad before = p;
  ASSERT_TRUE(d.decode(Bytes{0x01, 0x01}, p).ok());
  EXPECT_EQ(p.buttons, before.buttons);
  EXPECT_EQ(p.axes, before.axes);
  // Hat 0 is its null state.
  EXPECT_EQ(pressed(decode_ok(d, Bytes{0x02, 0x00, 0x00, 0x00, 0x00})), std::vector<int>{});
}

TEST(PadDecoder, ButtonArrayListsPressedButtons) {
  // Game Pad: X (8 bit) and buttons 1..8 as an array of two 8-bit slots (1..8, 0 = none).
  const Bytes desc = {0x05, 0x01, 0x09, 0x05, 0xA1, 0x01, 0x09, 0x30, 0x15, 0x00, 0x26, 0xFF,
                      0x00, 0x75, 0x08, 0x95, 0x01, 0x81, 0x02, 0x05, 0x09, 0x19, 0x01, 0x29,
                      0x08, 0x15, 0x01, 0x25, 0x08, 0x95, 0x02, 0x81, 0x00, 0xC0};
  PadDecoder d = decoder_for(desc);
  EXPECT_EQ(pressed(decode_ok(d, Bytes{128, 2, 4})), (std::vector<int>{pad::kB, pad::kY}));
  EXPECT_EQ(pressed(decode_ok(d, Bytes{128, 1, 0})), std::vector<int>{pad::kA});
  EXPECT_TRUE(pressed(decode_ok(d, Bytes{128, 0, 0})).empty());
}

TEST(PadDecoder, RefusesWrongLengthAndUnknownIdWithoutTouchingThePad) {
  PadDecoder plain = decoder_for(testing::kDirectInputPad);
  StandardPad p;
  p.buttons[pad::kA] = true;
  Status st = plain.decode(Bytes{1, 2, 3, 4, 5}, p);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message,
              HasSubstr("hid: test pad: input report 0 has 5 bytes; the descriptor declares 6"));
  st = plain.decode(Bytes(7, 0), p);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message, HasSubstr("has 7 bytes; the descriptor declares 6"));
  st = plain.decode(Bytes{}, p);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message, HasSubstr("hid: test pad: empty input report"));
  EXPECT_TRUE(p.buttons[pad::kA]);  // untouched

  PadDecoder ds = decoder_for(testing::kDualShock4);
  Bytes bt = ds4(128, 128, 128, 128, 15, 0, 0, 0);
  bt[0] = 0x11;  // the Bluetooth report id, not in the USB descriptor
  st = ds.decode(bt, p);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message,
              HasSubstr("input report id 17 (byte 0) is not declared by the report descriptor"));
  st = ds.decode(Bytes(10, 0x01), p);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message, HasSubstr("input report 1 has 10 bytes; the descriptor declares 64"));
}

TEST(PadDecoder, RefusesALayoutWithoutAGamepad) {
  // A consumer control only.
  const Bytes desc = {0x05, 0x0C, 0x09, 0x01, 0xA1, 0x01, 0x15, 0x00, 0x25, 0x01,
                      0x75, 0x01, 0x95, 0x01, 0x09, 0xE9, 0x81, 0x02, 0xC0};
  Expected<HidReportLayout> l = parse_hid_descriptor(desc, "kbd");
  ASSERT_TRUE(l.ok());
  EXPECT_FALSE(is_gamepad(*l));
  Expected<PadDecoder> d = PadDecoder::create(*l, nullptr, "volume knob");
  ASSERT_FALSE(d.ok());
  EXPECT_THAT(
      d.error().message,
      HasSubstr("hid: volume knob: the report descriptor has no Generic Desktop Gamepad or Joystick"));
}

TEST(PadDecoder, MappingHalfAxesInversionAndButtonsAsAxes) {
  // For the DirectInput pad: a0 X, a1 Y, a2 Z, a3 Rz.
  Expected<std::vector<PadMapping>> db = parse_gamecontrollerdb(
      "03000000790000000600000010010000,Test Pad,a:b2,lefty:a1~,rightx:+a2,dpleft:-a3,lefttrigger:b6,"
      "-righty:b8,+righty:h0.4,y:+a0,platform:Linux,",
      "db");
  ASSERT_TRUE(db.ok()) << db.error().message;
  PadDecoder d = decoder_for(testing::kDirectInputPad, &(*db)[0]);
  StandardPad p = decode_ok(d, direct_input(255, 255, 255, 0, 15, button(3) | button(7)));
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftY], -1.0f);                                  // inverted
  EXPECT_FLOAT_EQ(p.axes[pad::kRightX], 1.0f);                                  // +a2 at its top
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftTrigger], 1.0f);                             // button 7 (b6) held
  EXPECT_FLOAT_EQ(p.axes[pad::kRightY], 0.0f);                                  // neither half driven
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftX], 0.0f);                                   // unmapped
  EXPECT_EQ(pressed(p), (std::vector<int>{pad::kA, pad::kY, pad::kDpadLeft}));  // b2; X over half; Rz at -1

  p = decode_ok(d, direct_input(0, 0, 0, 255, 4, button(9)));
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftY], 1.0f);
  EXPECT_FLOAT_EQ(p.axes[pad::kRightX], -1.0f);       // +a2 with Z at its bottom
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftTrigger], -1.0f);  // released
  EXPECT_FLOAT_EQ(p.axes[pad::kRightY], 1.0f);  // +righty from the hat (down); -righty's b8 too, last wins
  EXPECT_TRUE(pressed(p).empty());
}

TEST(PadDecoder, MappingNamingControlsTheDeviceLacksReadsThemAsIdle) {
  // The DirectInput pad has 4 axes, 12 buttons and one hat.
  Expected<std::vector<PadMapping>> db = parse_gamecontrollerdb(
      "03000000000000000000000000000000,Too Big,a:b200,leftx:a8,righttrigger:a250,dpup:h3.1,b:b0,", "db");
  ASSERT_TRUE(db.ok()) << db.error().message;
  PadDecoder d = decoder_for(testing::kDirectInputPad, &(*db)[0]);
  const StandardPad p = decode_ok(d, direct_input(255, 255, 255, 255, 0, 0x0FFF));
  EXPECT_EQ(pressed(p), std::vector<int>{pad::kB});
  EXPECT_FLOAT_EQ(p.axes[pad::kLeftX], 0.0f);
  EXPECT_FLOAT_EQ(p.axes[pad::kRightTrigger], 0.0f);
}

TEST(GameControllerDb, ParsesLinuxLinesAndSkipsTheRest) {
  Expected<std::vector<PadMapping>> db = parse_gamecontrollerdb(
      "# Game Controller DB\n"
      "\n"
      "03000000ffffffff0000000000000000,Windows Pad,a:b0,platform:Windows,\r\n"
      "030000005E0400008E02000010010000,Xbox 360 Controller,a:b0,b:b1,leftx:a0,misc1:b11,paddle1:b12,"
      "-leftx:h0.8,lefttrigger:a2,crc:1234,hint:!SDL_X:1,platform:Linux,\r\n"
      "03000000000000000000000000000000,No Platform,x:b2\n",
      "gamecontrollerdb.txt");
  ASSERT_TRUE(db.ok()) << db.error().message;
  ASSERT_EQ(db->size(), 2u);
  const PadMapping& x = (*db)[0];
  EXPECT_EQ(x.guid, "030000005e0400008e02000010010000");  // lowercased
  EXPECT_EQ(x.name, "Xbox 360 Controller");
  ASSERT_EQ(x.binds.size(), 5u);  // misc1, paddle1, crc, hint, platform skipped
  EXPECT_FALSE(x.binds[0].target.is_axis);
  EXPECT_EQ(x.binds[0].target.index, pad::kA);
  EXPECT_EQ(x.binds[0].source.kind, PadSource::Kind::button);
  EXPECT_EQ(x.binds[0].source.index, 0);
  EXPECT_TRUE(x.binds[2].target.is_axis);
  EXPECT_EQ(x.binds[2].target.index, pad::kLeftX);
  EXPECT_EQ(x.binds[3].target.half, AxisHalf::negative);
  EXPECT_EQ(x.binds[3].source.kind, PadSource::Kind::hat);
  EXPECT_EQ(x.binds[3].source.index, 0);
  EXPECT_EQ(x.binds[3].source.hat_mask, 8);
  EXPECT_EQ(x.binds[4].source.kind, PadSource::Kind::axis);
  EXPECT_EQ(x.binds[4].source.index, 2);
  EXPECT_EQ((*db)[1].name, "No Platform");
}

TEST(GameControllerDb, ParsesHalfAndInvertedSources) {
  Expected<std::vector<PadMapping>> db =
      parse_gamecontrollerdb("03000000000000000000000000000000,P,leftx:-a3,lefty:+a4,rightx:a5~,", "db");
  ASSERT_TRUE(db.ok()) << db.error().message;
  const auto& b = (*db)[0].binds;
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].source.half, AxisHalf::negative);
  EXPECT_EQ(b[0].source.index, 3);
  EXPECT_EQ(b[1].source.half, AxisHalf::positive);
  EXPECT_TRUE(b[2].source.invert);
  EXPECT_EQ(b[2].source.half, AxisHalf::full);
}

struct BadLine {
  const char* name;
  const char* text;
  const char* message;
};

class GameControllerDbRefuses : public ::testing::TestWithParam<BadLine> {};

TEST_P(GameControllerDbRefuses, NamingLineAndField) {
  Expected<std::vector<PadMapping>> db = parse_gamecontrollerdb(GetParam().text, "my.db");
  ASSERT_FALSE(db.ok());
  EXPECT_THAT(db.error().message, HasSubstr(GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, GameControllerDbRefuses,
    ::testing::Values(
        BadLine{"ShortGuid", "# c\n0300,Pad,a:b0,\n",
                "hid: my.db: line 2 field 1: GUID \"0300\" is not 32 hex digits"},
        BadLine{"NoName", "03000000000000000000000000000000\n",
                "line 1 field 2: the controller name is missing"},
        BadLine{"EmptyName", "03000000000000000000000000000000,,a:b0\n",
                "line 1 field 2: the controller name is missing"},
        BadLine{"NoColon", "03000000000000000000000000000000,Pad,a:b0,b1,\n",
                "line 1 field 4: \"b1\" is not name:value"},
        BadLine{"BadKind", "03000000000000000000000000000000,Pad,a:x3\n",
                "line 1 field 3: \"a:x3\": the source is not a button (bN), axis (aN) or hat (hN.M)"},
        BadLine{"NoIndex", "03000000000000000000000000000000,Pad,a:b\n",
                "field 3: \"a:b\": the source needs an index"},
        BadLine{"IndexTooLarge", "03000000000000000000000000000000,Pad,a:b256\n",
                "the source needs an index 0..255"},
        BadLine{"HatWithoutMask", "03000000000000000000000000000000,Pad,dpup:h0\n",
                "the source needs a hat mask"},
        BadLine{"HatMaskZero", "03000000000000000000000000000000,Pad,dpup:h0.0\n", "hat mask outside 1..15"},
        BadLine{"Trailing", "03000000000000000000000000000000,Pad,a:b1x\n",
                "the source has trailing characters"},
        BadLine{"HalfButton", "03000000000000000000000000000000,Pad,a:+b1\n",
                "the source has +/- on a non-axis"},
        BadLine{"HalfOnButtonTarget", "03000000000000000000000000000000,Pad,+a:a1\n",
                "\"+a:a1\": +/- on a button"}),
    [](const ::testing::TestParamInfo<BadLine>& p) { return std::string(p.param.name); });

TEST(GameControllerDb, RefusesTooManyBinds) {
  std::string line = "03000000000000000000000000000000,Pad";
  for (int i = 0; i < 49; ++i) line += ",a:b0";
  Expected<std::vector<PadMapping>> db = parse_gamecontrollerdb(line, "db");
  ASSERT_FALSE(db.ok());
  EXPECT_THAT(db.error().message, HasSubstr("line 1 field 51: more than 48 controls"));
}

TEST(SdlGuid, IsLittleEndianWordsWithZeroPadding) {
  EXPECT_EQ(sdl_guid(0x0003, 0x045e, 0x028e, 0x0110), "030000005e0400008e02000010010000");
  EXPECT_EQ(sdl_guid(0x0005, 0x054c, 0x09cc, 0x8100), "050000004c050000cc09000000810000");
}

TEST(SdlGuid, FindMappingIgnoresTheNameCrcBytes) {
  std::vector<PadMapping> db(2);
  db[0].guid = "030000005e0400008e02000010010000";
  db[1].guid = "0300abcd4c050000c405000011010000";  // SDL 2.26+ with a CRC in bytes 2-3
  EXPECT_EQ(find_mapping(db, sdl_guid(3, 0x045e, 0x028e, 0x0110)), &db[0]);
  EXPECT_EQ(find_mapping(db, sdl_guid(3, 0x054c, 0x05c4, 0x0111)), &db[1]);
  EXPECT_EQ(find_mapping(db, sdl_guid(5, 0x054c, 0x05c4, 0x0111)), nullptr);
  EXPECT_EQ(find_mapping(db, "short"), nullptr);
}

}  // namespace
}  // namespace rhp::acquire
