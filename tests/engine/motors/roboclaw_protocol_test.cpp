// RoboClaw packets and replies, byte for byte (Basicmicro manual's framing).
#include "motors/roboclaw_protocol.hpp"

#include <cstring>

#include <gtest/gtest.h>

namespace sinew::roboclaw {
namespace {

TEST(RoboclawProtocol, CrcIsXmodem) {
  const char* check = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const std::uint8_t*>(check), std::strlen(check)), 0x31C3);  // CRC-16/XMODEM check value
  EXPECT_EQ(crc16(nullptr, 0), 0);
}

TEST(RoboclawProtocol, PacketsCarryBigEndianDataAndTheirCrc) {
  const Bytes t = set_serial_timeout(0x80, 1.0);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[0], 0x80);
  EXPECT_EQ(t[1], 14);
  EXPECT_EQ(t[2], 10);  // units of 100 ms
  EXPECT_EQ((t[3] << 8) | t[4], crc16(t.data(), 3));

  PositionCommand m1{1000, 2000, 3000, -5};
  const Bytes p = drive_to_position(0x81, 2, m1, true);
  ASSERT_EQ(p.size(), 2u + 16 + 1 + 2);
  EXPECT_EQ(p[1], 66);
  EXPECT_EQ(get_u32(&p[2]), 2000u);  // accel first (manual, command 65-67), then speed
  EXPECT_EQ(get_u32(&p[6]), 1000u);
  EXPECT_EQ(get_u32(&p[10]), 3000u);
  EXPECT_EQ(static_cast<std::int32_t>(get_u32(&p[14])), -5);
  EXPECT_EQ(p[18], 1);  // replace the buffer
  EXPECT_EQ((p[19] << 8) | p[20], crc16(p.data(), 19));

  const Bytes both = drive_both_to_position(0x82, m1, PositionCommand{1, 2, 3, 4}, false);
  ASSERT_EQ(both.size(), 2u + 32 + 1 + 2);
  EXPECT_EQ(both[1], 67);
  EXPECT_EQ(get_u32(&both[30]), 4u);
  EXPECT_EQ(both[34], 0);
}

Bytes reply_for(std::uint8_t address, Command command, Bytes data) {
  Bytes all{address, command};
  all.insert(all.end(), data.begin(), data.end());
  const std::uint16_t c = crc16(all);
  data.push_back(static_cast<std::uint8_t>(c >> 8));
  data.push_back(static_cast<std::uint8_t>(c & 0xFF));
  return data;
}

TEST(RoboclawProtocol, RepliesAreCheckedAndParsed) {
  Bytes data;
  put_u32(data, static_cast<std::uint32_t>(-1234));
  data.push_back(0x02);
  const Bytes good = reply_for(0x80, kReadEncoderM1, data);
  auto e = parse_encoder_reply(0x80, kReadEncoderM1, good);
  ASSERT_TRUE(e.ok()) << e.error().message;
  EXPECT_EQ(e->count, -1234);
  EXPECT_EQ(e->status, 0x02);
  // a flipped bit, the wrong command or a short reply are errors
  Bytes bad = good;
  bad[1] ^= 0x10;
  EXPECT_FALSE(parse_encoder_reply(0x80, kReadEncoderM1, bad).ok());
  EXPECT_FALSE(parse_encoder_reply(0x80, kReadEncoderM2, good).ok());
  EXPECT_FALSE(parse_encoder_reply(0x80, kReadEncoderM1, Bytes{0x01}).ok());

  Bytes two;
  put_u32(two, 7);
  put_u32(two, static_cast<std::uint32_t>(-9));
  auto b = parse_both_encoders_reply(0x83, reply_for(0x83, kReadBothEncoders, two));
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->first, 7);
  EXPECT_EQ(b->second, -9);
  EXPECT_FALSE(valid_address(0x7F));
  EXPECT_TRUE(valid_address(0x87));
}

}  // namespace
}  // namespace sinew::roboclaw
