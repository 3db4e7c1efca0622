#pragma once
// RoboClaw packet serial (Basicmicro RoboClaw user manual; facts in PLATFORM.md):
// a packet is address (0x80-0x87), command, data (multi-byte values
// big-endian), then CRC-16/XMODEM of everything before it, high byte first. A
// write is acknowledged by one 0xFF byte; a read reply is data followed by a
// CRC over the address and command sent plus the data received; an invalid
// packet gets no answer at all. This file only builds and checks bytes: the
// serial line and the playback loop are separate.
//
// Reads (16, 17, 21, 78) are sent as just [address, command], without a CRC;
// their reply's CRC covers those two bytes and the data. Writes carry a CRC and
// are acknowledged by 0xFF. Buffered position commands (65/66/67) carry accel,
// speed, deccel, position in that order (manual, commands 65-67).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/result.hpp"

namespace sinew::roboclaw {

using Bytes = std::vector<std::uint8_t>;

// CRC-16/XMODEM: polynomial 0x1021, initial value 0, MSB first, no final xor
std::uint16_t crc16(const std::uint8_t* data, std::size_t size, std::uint16_t crc = 0);
inline std::uint16_t crc16(const Bytes& b) { return crc16(b.data(), b.size()); }

enum Command : std::uint8_t {
  kSetSerialTimeout = 14,     // data: 1 byte, units of 100 ms (0 disables)
  kReadEncoderM1 = 16,
  kReadEncoderM2 = 17,
  kResetEncoders = 20,
  kDutyBoth = 34,             // data: duty M1, duty M2 (2 bytes each, signed, +-32767 = +-100%)
  kReadFirmwareVersion = 21,
  kSetEncoderM1 = 22,
  kSetEncoderM2 = 23,
  kBufferedPositionM1 = 65,   // speed accel/decel position with buffer flag
  kBufferedPositionM2 = 66,
  kBufferedPositionBoth = 67,
  kReadBothEncoders = 78,
};

inline bool valid_address(std::uint8_t a) { return a >= 0x80 && a <= 0x87; }

// a position set-point for one channel of command 65/66/67
struct PositionCommand {
  std::uint32_t speed = 0;         // counts per second (maximum speed towards the target)
  std::uint32_t acceleration = 0;  // counts per second^2
  std::uint32_t deceleration = 0;
  std::int32_t position = 0;       // encoder counts
};

// whole packets (CRC appended)
Bytes set_serial_timeout(std::uint8_t address, double seconds);
Bytes read_command(std::uint8_t address, Command command);  // 16, 17, 21, 78: [address, command], no CRC
// command 34 with zero duty on both channels: the stop packet (it also ends any buffered position command)
Bytes stop_both(std::uint8_t address);
Bytes reset_encoders(std::uint8_t address);
Bytes set_encoder(std::uint8_t address, int channel, std::int32_t count);  // channel 1 or 2
// buffered drive to position: replace = true drops queued commands (buffer flag 1)
Bytes drive_to_position(std::uint8_t address, int channel, const PositionCommand& c, bool replace);
Bytes drive_both_to_position(std::uint8_t address, const PositionCommand& m1, const PositionCommand& m2, bool replace);

// a reply to a read: the data bytes, checked against the CRC of address, command and data
Result<Bytes> check_read_reply(std::uint8_t address, Command command, const Bytes& reply);
// encoder replies: count (4 bytes) and status (1 byte)
struct EncoderReading {
  std::int32_t count = 0;
  std::uint8_t status = 0;
};
Result<EncoderReading> parse_encoder_reply(std::uint8_t address, Command command, const Bytes& reply);
Result<std::pair<std::int32_t, std::int32_t>> parse_both_encoders_reply(std::uint8_t address, const Bytes& reply);

// the firmware string of a command 21 reply: text, line feed, NUL, CRC; `reply` ends at the CRC
Result<std::string> parse_firmware_reply(std::uint8_t address, const Bytes& reply);

// is this a read command (no CRC from the host) and how many data bytes does a
// packet of this command carry after [address, command]; nullopt: not a command we use
bool is_read_command(std::uint8_t command);
std::optional<std::size_t> write_data_size(std::uint8_t command);

// one line of human-readable meaning for a packet sent and for a reply to it
std::string describe_packet(const Bytes& packet);
std::string describe_reply(std::uint8_t address, std::uint8_t command, const Bytes& reply);
std::string to_hex(const Bytes& b);
std::string hex_byte(std::uint8_t v);  // "0x80"

// big-endian helpers
void put_u32(Bytes& b, std::uint32_t v);
std::uint32_t get_u32(const std::uint8_t* p);

}  // namespace sinew::roboclaw
