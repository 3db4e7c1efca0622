#include "motors/roboclaw_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sinew::roboclaw {
namespace {

Bytes with_crc(Bytes b) {
  const std::uint16_t c = crc16(b);
  b.push_back(static_cast<std::uint8_t>(c >> 8));
  b.push_back(static_cast<std::uint8_t>(c & 0xFF));
  return b;
}

void put_position(Bytes& b, const PositionCommand& c) {
  put_u32(b, c.speed);
  put_u32(b, c.acceleration);
  put_u32(b, c.deceleration);
  put_u32(b, static_cast<std::uint32_t>(c.position));
}

std::string hex(std::uint8_t v) {
  char s[8];
  std::snprintf(s, sizeof s, "0x%02X", v);
  return s;
}

}  // namespace

std::uint16_t crc16(const std::uint8_t* data, std::size_t size, std::uint16_t crc) {
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= static_cast<std::uint16_t>(data[i]) << 8;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 0x8000) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021) : static_cast<std::uint16_t>(crc << 1);
  }
  return crc;
}

void put_u32(Bytes& b, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) b.push_back(static_cast<std::uint8_t>((v >> shift) & 0xFF));
}

std::uint32_t get_u32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}

Bytes set_serial_timeout(std::uint8_t address, double seconds) {
  const double tenths = std::round(std::clamp(seconds, 0.0, 25.5) * 10);
  return with_crc({address, kSetSerialTimeout, static_cast<std::uint8_t>(tenths)});
}

Bytes read_command(std::uint8_t address, Command command) { return with_crc({address, command}); }

Bytes reset_encoders(std::uint8_t address) { return with_crc({address, kResetEncoders}); }

Bytes set_encoder(std::uint8_t address, int channel, std::int32_t count) {
  Bytes b{address, channel == 1 ? kSetEncoderM1 : kSetEncoderM2};
  put_u32(b, static_cast<std::uint32_t>(count));
  return with_crc(b);
}

Bytes drive_to_position(std::uint8_t address, int channel, const PositionCommand& c, bool replace) {
  Bytes b{address, channel == 1 ? kBufferedPositionM1 : kBufferedPositionM2};
  put_position(b, c);
  b.push_back(replace ? 1 : 0);
  return with_crc(b);
}

Bytes drive_both_to_position(std::uint8_t address, const PositionCommand& m1, const PositionCommand& m2, bool replace) {
  // command 67: M1 speed, accel, decel, position, then M2's, then the buffer flag
  Bytes b{address, kBufferedPositionBoth};
  put_position(b, m1);
  put_position(b, m2);
  b.push_back(replace ? 1 : 0);
  return with_crc(b);
}

Result<Bytes> check_read_reply(std::uint8_t address, Command command, const Bytes& reply) {
  if (reply.size() < 2)
    return Error::io("controller " + hex(address) + ": reply to command " + std::to_string(command) + " is " +
                     std::to_string(reply.size()) + " bytes, too short for a CRC (check the wiring and the baud rate)");
  std::uint16_t crc = crc16(&address, 1);
  const std::uint8_t cmd = command;
  crc = crc16(&cmd, 1, crc);
  crc = crc16(reply.data(), reply.size() - 2, crc);
  const std::uint16_t got = static_cast<std::uint16_t>((reply[reply.size() - 2] << 8) | reply[reply.size() - 1]);
  if (crc != got)
    return Error::io("controller " + hex(address) + ": bad CRC on the reply to command " + std::to_string(command) +
                     " (line noise or a wrong baud rate)");
  return Bytes(reply.begin(), reply.end() - 2);
}

Result<EncoderReading> parse_encoder_reply(std::uint8_t address, Command command, const Bytes& reply) {
  auto data = check_read_reply(address, command, reply);
  if (!data) return data.error();
  if (data->size() != 5)
    return Error::io("controller " + hex(address) + ": encoder reply has " + std::to_string(data->size()) +
                     " data bytes, expected 5");
  return EncoderReading{static_cast<std::int32_t>(get_u32(data->data())), (*data)[4]};
}

Result<std::pair<std::int32_t, std::int32_t>> parse_both_encoders_reply(std::uint8_t address, const Bytes& reply) {
  auto data = check_read_reply(address, kReadBothEncoders, reply);
  if (!data) return data.error();
  if (data->size() != 8)
    return Error::io("controller " + hex(address) + ": both-encoders reply has " + std::to_string(data->size()) +
                     " data bytes, expected 8");
  return std::make_pair(static_cast<std::int32_t>(get_u32(data->data())),
                        static_cast<std::int32_t>(get_u32(data->data() + 4)));
}

}  // namespace sinew::roboclaw
