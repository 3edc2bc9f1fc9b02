#include "rhp/core/binary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

namespace {

using ::testing::HasSubstr;

TEST(BinaryWriter, LittleEndianFixedWidths) {
  std::vector<std::uint8_t> bytes;
  rhp::BinaryWriter w(bytes);
  w.u16(0x0102);
  w.u32(0x03040506);
  w.i8(-1);
  EXPECT_EQ(bytes, (std::vector<std::uint8_t>{0x02, 0x01, 0x06, 0x05, 0x04, 0x03, 0xff}));
}

TEST(BinaryWriter, VarintTable) {
  struct Case {
    std::uint64_t value;
    std::vector<std::uint8_t> bytes;
  };
  const Case cases[] = {
      {0, {0x00}},         {1, {0x01}},
      {127, {0x7f}},       {128, {0x80, 0x01}},
      {300, {0xac, 0x02}}, {~0ull, {0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x01}},
  };
  for (const Case& c : cases) {
    std::vector<std::uint8_t> bytes;
    rhp::BinaryWriter w(bytes);
    w.varuint(c.value);
    EXPECT_EQ(bytes, c.bytes) << c.value;
    rhp::BinaryReader r(bytes, "test");
    EXPECT_EQ(r.varuint(), c.value);
    EXPECT_TRUE(r.finish().ok());
  }
}

TEST(BinaryReader, RoundTripsEveryType) {
  std::vector<std::uint8_t> bytes;
  rhp::BinaryWriter w(bytes);
  w.u8(200);
  w.i16(-300);
  w.i32(-70000);
  w.u64(0x0123456789abcdefull);
  w.fixed(rhp::Fixed::from_ratio(-3, 2));
  w.boolean(true);
  rhp::BinaryReader r(bytes, "state");
  EXPECT_EQ(r.u8(), 200);
  EXPECT_EQ(r.i16(), -300);
  EXPECT_EQ(r.i32(), -70000);
  EXPECT_EQ(r.u64(), 0x0123456789abcdefull);
  EXPECT_EQ(r.fixed(), rhp::Fixed::from_ratio(-3, 2));
  EXPECT_TRUE(r.boolean());
  EXPECT_TRUE(r.finish().ok());
}

TEST(BinaryReader, TruncationNamesDataAndOffset) {
  const std::vector<std::uint8_t> bytes = {1, 2, 3};
  rhp::BinaryReader r(bytes, "save state");
  (void)r.u16();
  EXPECT_EQ(r.u32(), 0u);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error_message(), "save state: truncated: needs 4 more bytes, has 1 at byte 2");
  // Later reads keep the first error.
  (void)r.u8();
  EXPECT_THAT(r.error_message(), HasSubstr("at byte 2"));
}

TEST(BinaryReader, CountOverCapacityIsRefused) {
  std::vector<std::uint8_t> bytes;
  rhp::BinaryWriter w(bytes);
  w.varuint(1000);
  rhp::BinaryReader r(bytes, "packet");
  EXPECT_EQ(r.count(64, "symbol"), 0u);
  EXPECT_EQ(r.error_message(), "packet: symbol count 1000 is over the limit of 64 at byte 2");
}

TEST(BinaryReader, TrailingBytesFailFinish) {
  const std::vector<std::uint8_t> bytes = {7, 8};
  rhp::BinaryReader r(bytes, "packet");
  (void)r.u8();
  auto s = r.finish();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "packet: 1 trailing bytes at byte 1");
}

TEST(BinaryReader, OverlongVarintIsRefused) {
  const std::vector<std::uint8_t> bytes = {0x80, 0x00};
  rhp::BinaryReader r(bytes, "packet");
  (void)r.varuint();
  EXPECT_THAT(r.error_message(), HasSubstr("over-long varint"));
}

TEST(BinaryReader, BadBooleanIsRefused) {
  const std::vector<std::uint8_t> bytes = {2};
  rhp::BinaryReader r(bytes, "state");
  (void)r.boolean();
  EXPECT_THAT(r.error_message(), HasSubstr("boolean byte must be 0 or 1, is 2"));
}

TEST(Checksum, DependsOnEveryByte) {
  const std::vector<std::uint8_t> a = {1, 2, 3, 4};
  const std::vector<std::uint8_t> b = {1, 2, 3, 5};
  EXPECT_EQ(rhp::checksum(a), rhp::checksum(a));
  EXPECT_NE(rhp::checksum(a), rhp::checksum(b));
  // XXH3-64 of the empty input is a published constant.
  EXPECT_EQ(rhp::checksum({}), 0x2D06800538D394C2ull);
}

}  // namespace
