#include "rhp/acquire/hid_descriptor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "tests/rhp/acquire/hid_test_descriptors.h"

namespace rhp::acquire {
namespace {

using ::testing::HasSubstr;
using Bytes = std::vector<std::uint8_t>;

HidReportLayout parse_ok(const Bytes& d) {
  Expected<HidReportLayout> l = parse_hid_descriptor(d, "test");
  EXPECT_TRUE(l.ok()) << (l.ok() ? "" : l.error().message);
  return l.ok() ? std::move(l).value() : HidReportLayout{};
}

std::string parse_error(const Bytes& d) {
  Expected<HidReportLayout> l = parse_hid_descriptor(d, "pad.bin");
  EXPECT_FALSE(l.ok());
  return l.ok() ? "" : l.error().message;
}

// A Game Pad application around `body`.
Bytes in_gamepad(const Bytes& body) {
  // push_back, not insert: GCC 12's -Warray-bounds misreads inserting into a 6-byte vector.
  Bytes d;
  d.reserve(body.size() + 7);
  for (const int b : {0x05, 0x01, 0x09, 0x05, 0xA1, 0x01}) d.push_back(static_cast<std::uint8_t>(b));
  for (const std::uint8_t b : body) d.push_back(b);
  d.push_back(0xC0);
  return d;
}

TEST(HidDescriptor, DirectInputPadLaysOutAxesHatAndButtons) {
  const HidReportLayout l = parse_ok(testing::kDirectInputPad);
  EXPECT_FALSE(l.uses_report_ids);
  ASSERT_EQ(l.reports.size(), 1u);
  const HidReport& r = l.reports[0];
  EXPECT_EQ(r.report_id, 0);
  EXPECT_EQ(r.byte_length, 6u);
  ASSERT_EQ(r.fields.size(), 17u);
  const std::uint16_t axes[] = {0x30, 0x31, 0x32, 0x35};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(r.fields[i].usage_page, 0x01);
    EXPECT_EQ(r.fields[i].usage, axes[i]);
    EXPECT_EQ(r.fields[i].bit_offset, 8 * i);
    EXPECT_EQ(r.fields[i].bit_size, 8);
    EXPECT_EQ(r.fields[i].logical_min, 0);
    EXPECT_EQ(r.fields[i].logical_max, 255);
    EXPECT_TRUE(r.fields[i].is_variable);
    EXPECT_EQ(r.fields[i].application_page, 0x01);
    EXPECT_EQ(r.fields[i].application_usage, 0x05);
  }
  EXPECT_EQ(r.fields[4].usage, 0x39);
  EXPECT_EQ(r.fields[4].bit_offset, 32u);
  EXPECT_EQ(r.fields[4].bit_size, 4);
  EXPECT_EQ(r.fields[4].logical_max, 7);
  for (std::size_t b = 0; b < 12; ++b) {
    const HidField& f = r.fields[5 + b];
    EXPECT_EQ(f.usage_page, 0x09);
    EXPECT_EQ(f.usage, b + 1);
    EXPECT_EQ(f.bit_offset, 36 + b);
    EXPECT_EQ(f.bit_size, 1);
    EXPECT_EQ(f.logical_max, 1);
  }
}

TEST(HidDescriptor, DualShock4ReportOneHasIdByteAndSixtyFourBytes) {
  const HidReportLayout l = parse_ok(testing::kDualShock4);
  EXPECT_TRUE(l.uses_report_ids);
  ASSERT_EQ(l.reports.size(), 1u);  // the output report is not kept
  const HidReport& r = l.reports[0];
  EXPECT_EQ(r.report_id, 1);
  EXPECT_EQ(r.byte_length, 64u);
  // 4 sticks, hat, 14 buttons, counter, 2 triggers, 54 vendor bytes.
  ASSERT_EQ(r.fields.size(), 4u + 1 + 14 + 1 + 2 + 54);
  EXPECT_EQ(r.fields[0].usage, 0x30);
  EXPECT_EQ(r.fields[0].bit_offset, 8u);  // after the id byte
  EXPECT_EQ(r.fields[3].usage, 0x35);
  EXPECT_EQ(r.fields[4].usage, 0x39);
  EXPECT_EQ(r.fields[4].bit_offset, 40u);
  EXPECT_EQ(r.fields[5].usage, 1);
  EXPECT_EQ(r.fields[5].bit_offset, 44u);
  EXPECT_EQ(r.fields[18].usage, 14);
  EXPECT_EQ(r.fields[18].bit_offset, 57u);
  EXPECT_EQ(r.fields[19].usage_page, 0xFF00);
  EXPECT_EQ(r.fields[19].bit_size, 6);
  EXPECT_EQ(r.fields[20].usage, 0x33);
  EXPECT_EQ(r.fields[20].bit_offset, 64u);
  EXPECT_EQ(r.fields[21].usage, 0x34);
  EXPECT_EQ(r.fields[21].bit_offset, 72u);
  for (const HidField& f : r.fields) EXPECT_EQ(f.report_id, 1);
}

TEST(HidDescriptor, SwitchProStyleDropsPaddingAndReadsFourByteLogicalMax) {
  const HidReportLayout l = parse_ok(testing::kSwitchProStyle);
  ASSERT_EQ(l.reports.size(), 1u);
  const HidReport& r = l.reports[0];
  EXPECT_EQ(r.report_id, 0x3F);
  EXPECT_EQ(r.byte_length, 12u);
  ASSERT_EQ(r.fields.size(), 16u + 1 + 4);  // the 4-bit constant is dropped
  EXPECT_EQ(r.fields[16].usage, 0x39);
  EXPECT_EQ(r.fields[16].bit_offset, 24u);
  EXPECT_EQ(r.fields[17].usage, 0x30);
  EXPECT_EQ(r.fields[17].bit_offset, 32u);  // after the padding
  EXPECT_EQ(r.fields[17].bit_size, 16);
  EXPECT_EQ(r.fields[17].logical_max, 65535);
  EXPECT_EQ(r.fields[20].usage, 0x34);
  EXPECT_EQ(r.fields[20].bit_offset, 80u);
}

TEST(HidDescriptor, ReportIdsSplitReportsAndPopRestoresGlobals) {
  const HidReportLayout l = parse_ok(testing::kReportIdJoystick);
  EXPECT_TRUE(l.uses_report_ids);
  ASSERT_EQ(l.reports.size(), 2u);
  const HidReport* consumer = l.find(1);
  const HidReport* joystick = l.find(2);
  ASSERT_NE(consumer, nullptr);
  ASSERT_NE(joystick, nullptr);
  EXPECT_EQ(l.find(3), nullptr);
  EXPECT_EQ(consumer->byte_length, 2u);
  ASSERT_EQ(consumer->fields.size(), 2u);
  EXPECT_EQ(consumer->fields[0].usage_page, 0x0C);
  EXPECT_EQ(consumer->fields[0].usage, 0xE9);
  EXPECT_EQ(consumer->fields[0].application_usage, 0x01);
  EXPECT_EQ(joystick->byte_length, 5u);
  ASSERT_EQ(joystick->fields.size(), 2u + 8 + 1);
  EXPECT_EQ(joystick->fields[0].logical_min, -127);
  EXPECT_EQ(joystick->fields[0].logical_max, 127);
  // Inside the Physical collection the field still belongs to the Joystick application.
  EXPECT_EQ(joystick->fields[0].application_page, 0x01);
  EXPECT_EQ(joystick->fields[0].application_usage, 0x04);
  EXPECT_EQ(joystick->fields[0].application_index, 1);
  EXPECT_EQ(joystick->fields[10].usage, 0x39);
  EXPECT_EQ(joystick->fields[10].logical_min, 1);
  EXPECT_EQ(joystick->fields[10].bit_offset, 32u);
  EXPECT_EQ(l.field_count(), 13u);
  EXPECT_EQ(l.max_report_bytes(), 5u);
}

TEST(HidDescriptor, ExtendedUsageCarriesItsOwnPage) {
  // Usage (32-bit 0x00010030: Generic Desktop X) while the page is Button.
  const HidReportLayout l = parse_ok(
      in_gamepad({0x05, 0x09, 0x0B, 0x30, 0x00, 0x01, 0x00, 0x09, 0x02, 0x75, 0x08, 0x95, 0x02, 0x81, 0x02}));
  ASSERT_EQ(l.reports.size(), 1u);
  ASSERT_EQ(l.reports[0].fields.size(), 2u);
  EXPECT_EQ(l.reports[0].fields[0].usage_page, 0x01);
  EXPECT_EQ(l.reports[0].fields[0].usage, 0x30);
  EXPECT_EQ(l.reports[0].fields[1].usage_page, 0x09);
  EXPECT_EQ(l.reports[0].fields[1].usage, 0x02);
}

TEST(HidDescriptor, ArrayGivesOneSlotPerCountWithTheFirstUsage) {
  // Buttons 1..8 as an array of two 8-bit slots, values 1..8.
  const HidReportLayout l = parse_ok(in_gamepad(
      {0x05, 0x09, 0x19, 0x01, 0x29, 0x08, 0x15, 0x01, 0x25, 0x08, 0x75, 0x08, 0x95, 0x02, 0x81, 0x00}));
  ASSERT_EQ(l.reports[0].fields.size(), 2u);
  for (const HidField& f : l.reports[0].fields) {
    EXPECT_FALSE(f.is_variable);
    EXPECT_EQ(f.usage, 1);
    EXPECT_EQ(f.logical_min, 1);
  }
  EXPECT_EQ(l.reports[0].fields[1].bit_offset, 8u);
}

TEST(HidDescriptor, LongItemsAndUnknownLocalsAreSkipped) {
  const HidReportLayout l = parse_ok(in_gamepad({0xFE, 0x02, 0x10, 0xAA, 0xBB, 0x39, 0x01, 0x79, 0x02, 0x09,
                                                 0x30, 0x75, 0x08, 0x95, 0x01, 0x81, 0x02}));
  ASSERT_EQ(l.reports[0].fields.size(), 1u);
  EXPECT_EQ(l.reports[0].fields[0].usage, 0x30);
}

struct BadDescriptor {
  const char* name;
  Bytes bytes;
  const char* message;
};

class HidDescriptorRefuses : public ::testing::TestWithParam<BadDescriptor> {};

TEST_P(HidDescriptorRefuses, NamingTheByteOffset) {
  const std::string msg = parse_error(GetParam().bytes);
  EXPECT_THAT(msg, HasSubstr("hid: pad.bin: report descriptor byte "));
  EXPECT_THAT(msg, HasSubstr(GetParam().message));
}

Bytes repeat(std::uint8_t b, int n) { return Bytes(static_cast<std::size_t>(n), b); }
// `n` Collection (Physical) items, none closed.
Bytes nested(int n) {
  Bytes b;
  for (int i = 0; i < n; ++i) b.insert(b.end(), {0xA1, 0x00});
  return b;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, HidDescriptorRefuses,
    ::testing::Values(
        BadDescriptor{"Empty", {}, "byte 0: the descriptor is empty"},
        BadDescriptor{
            "TruncatedFirstItem", {0x05}, "byte 0: truncated item (prefix 0x05 wants 1 data bytes, 0 left)"},
        BadDescriptor{"TruncatedMidway",
                      Bytes(testing::kDirectInputPad.begin(), testing::kDirectInputPad.begin() + 9),
                      "byte 8: truncated item (prefix 0x26 wants 2"},
        BadDescriptor{
            "TruncatedLongItem", {0x05, 0x01, 0xFE, 0x05, 0x10, 0x00}, "byte 2: truncated long item"},
        BadDescriptor{"ReportSizeZero", in_gamepad({0x75, 0x00}), "byte 6: Report Size 0 is outside 1..32"},
        BadDescriptor{"ReportSize33", in_gamepad({0x75, 0x21}), "byte 6: Report Size 33 is outside 1..32"},
        BadDescriptor{"InputWithoutReportSize", in_gamepad({0x95, 0x01, 0x09, 0x30, 0x81, 0x02}),
                      "byte 10: Input item with Report Size 0"},
        BadDescriptor{"ReportOverCap", in_gamepad({0x09, 0x30, 0x75, 0x20, 0x96, 0x2C, 0x01, 0x81, 0x02}),
                      "byte 13: Input report 0 grows to 9600 bits; at most 8192"},
        BadDescriptor{"TooManyFields", in_gamepad({0x09, 0x30, 0x75, 0x01, 0x96, 0x01, 0x04, 0x81, 0x02}),
                      "byte 13: more than 1024 Input fields"},
        BadDescriptor{"CollectionsTooDeep", nested(17), "byte 32: collections nested deeper than 16"},
        BadDescriptor{"EndCollectionFirst", {0xC0}, "byte 0: End Collection without an open collection"},
        BadDescriptor{"CollectionLeftOpen",
                      {0x05, 0x01, 0x09, 0x05, 0xA1, 0x01, 0x09, 0x30, 0x75, 0x08, 0x95, 0x01, 0x81, 0x02},
                      "byte 14: 1 collection(s) still open"},
        BadDescriptor{"PopWithoutPush", in_gamepad({0xB4}), "byte 6: Pop without Push"},
        BadDescriptor{"PushTooDeep", in_gamepad(repeat(0xA4, 9)), "byte 14: Push deeper than 8"},
        BadDescriptor{"ReportIdZero", in_gamepad({0x85, 0x00}), "byte 6: Report ID 0 is outside 1..255"},
        BadDescriptor{"UsageRangeInverted", in_gamepad({0x05, 0x09, 0x19, 0x05, 0x29, 0x01}),
                      "byte 10: Usage Minimum 0x05 is above Usage Maximum 0x01"},
        BadDescriptor{"UsageRangeTooLarge", in_gamepad({0x05, 0x09, 0x1A, 0x00, 0x00, 0x2A, 0x00, 0x10}),
                      "byte 11: usage range 0x00..0x1000 is larger than 1024 usages"},
        BadDescriptor{"NoInputField",
                      {0x05, 0x01, 0x09, 0x05, 0xA1, 0x01, 0xC0},
                      "byte 7: the descriptor declares no Input field"},
        BadDescriptor{"Garbage", {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'}, "byte 11:"}),
    [](const ::testing::TestParamInfo<BadDescriptor>& p) { return std::string(p.param.name); });

TEST(HidDescriptor, RefusesAnOversizedDescriptor) {
  const std::string msg = parse_error(Bytes(kMaxHidDescriptorBytes + 1, 0x00));
  EXPECT_THAT(msg, HasSubstr("byte 0: the descriptor has 4097 bytes; at most 4096"));
}

struct ExtractCase {
  std::uint32_t bit_offset;
  std::uint8_t bit_size;
  std::int32_t logical_min;
  std::int32_t expected;
};

TEST(HidExtract, ReadsLittleEndianBitsAndSignExtends) {
  const Bytes report = {0x34, 0x12, 0xF0, 0x80, 0xFF, 0xFF, 0xFF, 0x7F};
  const ExtractCase cases[] = {
      {0, 8, 0, 0x34},
      {0, 16, 0, 0x1234},
      {4, 8, 0, 0x23},
      {4, 4, 0, 0x3},
      {20, 4, 0, 0xF},
      {20, 4, -8, -1},
      {16, 8, -128, -16},
      {24, 8, 0, 0x80},
      {24, 8, -128, -128},
      {32, 32, 0, 0x7FFFFFFF},
      {8, 16, -32768, 0xF012 - 0x10000},
      {2, 1, 0, 1},
      {3, 1, 0, 0},
  };
  for (const ExtractCase& c : cases) {
    HidField f;
    f.bit_offset = c.bit_offset;
    f.bit_size = c.bit_size;
    f.logical_min = c.logical_min;
    EXPECT_EQ(extract(f, report), c.expected) << "offset " << c.bit_offset << " size " << int{c.bit_size};
  }
}

TEST(HidExtract, RefusesShortReportsAndOtherIds) {
  HidField f;
  f.report_id = 2;
  f.bit_offset = 8;
  f.bit_size = 16;
  EXPECT_EQ(extract(f, Bytes{0x02, 0x01, 0x02}), 0x0201);
  EXPECT_EQ(extract(f, Bytes{0x02, 0x01}), std::nullopt);
  EXPECT_EQ(extract(f, Bytes{0x03, 0x01, 0x02}), std::nullopt);
  EXPECT_EQ(extract(f, Bytes{}), std::nullopt);
  f.report_id = 0;
  f.bit_offset = 0;
  f.bit_size = 1;
  EXPECT_EQ(extract(f, Bytes{}), std::nullopt);
}

}  // namespace
}  // namespace rhp::acquire
