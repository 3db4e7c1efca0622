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

// manual, commands 65-67: accel, speed, deccel, position
void put_position(Bytes& b, const PositionCommand& c) {
  put_u32(b, c.acceleration);
  put_u32(b, c.speed);
  put_u32(b, c.deceleration);
  put_u32(b, static_cast<std::uint32_t>(c.position));
}

}  // namespace

std::string hex_byte(std::uint8_t v) {
  char s[8];
  std::snprintf(s, sizeof s, "0x%02X", v);
  return s;
}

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

Bytes read_command(std::uint8_t address, Command command) { return {address, command}; }

Bytes stop_both(std::uint8_t address) { return with_crc({address, kDutyBoth, 0, 0, 0, 0}); }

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
  // command 67: M1 accel, speed, decel, position, then M2's, then the buffer flag
  Bytes b{address, kBufferedPositionBoth};
  put_position(b, m1);
  put_position(b, m2);
  b.push_back(replace ? 1 : 0);
  return with_crc(b);
}

Result<Bytes> check_read_reply(std::uint8_t address, Command command, const Bytes& reply) {
  if (reply.size() < 2)
    return Error::io("controller " + hex_byte(address) + ": reply to command " + std::to_string(command) + " is " +
                     std::to_string(reply.size()) + " bytes, too short for a CRC (check the wiring and the baud rate)");
  std::uint16_t crc = crc16(&address, 1);
  const std::uint8_t cmd = command;
  crc = crc16(&cmd, 1, crc);
  crc = crc16(reply.data(), reply.size() - 2, crc);
  const std::uint16_t got = static_cast<std::uint16_t>((reply[reply.size() - 2] << 8) | reply[reply.size() - 1]);
  if (crc != got)
    return Error::io("controller " + hex_byte(address) + ": bad CRC on the reply to command " + std::to_string(command) +
                     " (line noise or a wrong baud rate)");
  return Bytes(reply.begin(), reply.end() - 2);
}

Result<EncoderReading> parse_encoder_reply(std::uint8_t address, Command command, const Bytes& reply) {
  auto data = check_read_reply(address, command, reply);
  if (!data) return data.error();
  if (data->size() != 5)
    return Error::io("controller " + hex_byte(address) + ": encoder reply has " + std::to_string(data->size()) +
                     " data bytes, expected 5");
  return EncoderReading{static_cast<std::int32_t>(get_u32(data->data())), (*data)[4]};
}

Result<std::pair<std::int32_t, std::int32_t>> parse_both_encoders_reply(std::uint8_t address, const Bytes& reply) {
  auto data = check_read_reply(address, kReadBothEncoders, reply);
  if (!data) return data.error();
  if (data->size() != 8)
    return Error::io("controller " + hex_byte(address) + ": both-encoders reply has " + std::to_string(data->size()) +
                     " data bytes, expected 8");
  return std::make_pair(static_cast<std::int32_t>(get_u32(data->data())),
                        static_cast<std::int32_t>(get_u32(data->data() + 4)));
}

Result<std::string> parse_firmware_reply(std::uint8_t address, const Bytes& reply) {
  auto data = check_read_reply(address, kReadFirmwareVersion, reply);
  if (!data) return data.error();
  if (data->empty() || data->back() != 0)
    return Error::io("controller " + hex_byte(address) + ": firmware reply does not end in NUL");
  std::string text(data->begin(), data->end() - 1);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

bool is_read_command(std::uint8_t c) {
  return c == kReadEncoderM1 || c == kReadEncoderM2 || c == kReadFirmwareVersion || c == kReadBothEncoders;
}

std::optional<std::size_t> write_data_size(std::uint8_t c) {
  switch (c) {
    case kSetSerialTimeout: return 1;
    case kResetEncoders: return 0;
    case kSetEncoderM1:
    case kSetEncoderM2: return 4;
    case kDutyBoth: return 4;
    case kBufferedPositionM1:
    case kBufferedPositionM2: return 17;
    case kBufferedPositionBoth: return 33;
    default: return std::nullopt;
  }
}

std::string to_hex(const Bytes& b) {
  std::string s;
  char t[4];
  for (std::uint8_t v : b) {
    std::snprintf(t, sizeof t, "%02X", v);
    if (!s.empty()) s += ' ';
    s += t;
  }
  return s;
}

namespace {

std::string position_text(const std::uint8_t* p) {
  char b[128];
  std::snprintf(b, sizeof b, "position %d speed %u accel %u deccel %u", static_cast<std::int32_t>(get_u32(p + 12)),
                get_u32(p + 4), get_u32(p), get_u32(p + 8));
  return b;
}

}  // namespace

std::string describe_packet(const Bytes& p) {
  if (p.size() < 2) return "incomplete packet";
  const std::uint8_t c = p[1];
  const std::string to = "controller " + hex_byte(p[0]) + ": ";
  const std::size_t n = p.size() - 2;  // bytes after address and command
  switch (c) {
    case kReadEncoderM1: return to + "read encoder M1";
    case kReadEncoderM2: return to + "read encoder M2";
    case kReadFirmwareVersion: return to + "read firmware version";
    case kReadBothEncoders: return to + "read both encoders";
    case kResetEncoders: return to + "reset both encoders to 0";
    case kSetSerialTimeout:
      if (n >= 1) return to + "set serial timeout " + std::to_string(p[2] / 10.0).substr(0, 4) + " s";
      break;
    case kSetEncoderM1:
    case kSetEncoderM2:
      if (n >= 4)
        return to + "set encoder M" + (c == kSetEncoderM1 ? "1" : "2") + " to " +
               std::to_string(static_cast<std::int32_t>(get_u32(&p[2])));
      break;
    case kDutyBoth:
      if (n >= 4) {
        const auto d1 = static_cast<std::int16_t>((p[2] << 8) | p[3]), d2 = static_cast<std::int16_t>((p[4] << 8) | p[5]);
        if (d1 == 0 && d2 == 0) return to + "STOP both motors (duty 0)";
        return to + "duty M1 " + std::to_string(d1) + " M2 " + std::to_string(d2);
      }
      break;
    case kBufferedPositionM1:
    case kBufferedPositionM2:
      if (n >= 17)
        return to + "drive M" + (c == kBufferedPositionM1 ? "1" : "2") + " to " + position_text(&p[2]) +
               (p[18] ? " (replace)" : " (queue)");
      break;
    case kBufferedPositionBoth:
      if (n >= 33)
        return to + "drive M1 to " + position_text(&p[2]) + "; M2 to " + position_text(&p[18]) +
               (p[34] ? " (replace)" : " (queue)");
      break;
    default: break;
  }
  return to + "command " + std::to_string(c);
}

std::string describe_reply(std::uint8_t address, std::uint8_t command, const Bytes& r) {
  if (r.empty()) return "no reply";
  if (!is_read_command(command)) return r.size() == 1 && r[0] == 0xFF ? "ack" : "unexpected reply to a write";
  switch (command) {
    case kReadFirmwareVersion: {
      auto f = parse_firmware_reply(address, r);
      return f ? "firmware \"" + *f + "\"" : f.error().message;
    }
    case kReadBothEncoders: {
      auto e = parse_both_encoders_reply(address, r);
      return e ? "encoders M1 " + std::to_string(e->first) + " M2 " + std::to_string(e->second) : e.error().message;
    }
    default: {
      auto e = parse_encoder_reply(address, static_cast<Command>(command), r);
      return e ? "encoder " + std::to_string(e->count) : e.error().message;
    }
  }
}

}  // namespace sinew::roboclaw
