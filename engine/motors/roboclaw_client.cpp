#include "motors/roboclaw_client.hpp"

#include <cstdio>

namespace sinew {
namespace {

using roboclaw::Bytes;
using roboclaw::hex_byte;

}  // namespace

std::string packet_log_csv(const std::vector<PacketLogEntry>& entries) {
  std::string s = "time_s,direction,address,command,hex,meaning\n";
  char b[64];
  for (const PacketLogEntry& e : entries) {
    std::snprintf(b, sizeof b, "%.6f,%s,0x%02X,%d,", e.time, e.sent ? "sent" : "received", e.address, e.command);
    s += b;
    s += roboclaw::to_hex(e.bytes);
    s += ",\"";
    for (char c : e.meaning) s += c == '"' ? std::string("\"\"") : std::string(1, c);
    s += "\"\n";
  }
  return s;
}

std::string packet_log_line(const PacketLogEntry& e) {
  char b[64];
  std::snprintf(b, sizeof b, "%9.4f s  %s  ", e.time, e.sent ? "->" : "<-");
  return std::string(b) + roboclaw::to_hex(e.bytes) + "  " + e.meaning;
}

RoboclawClient::RoboclawClient(SerialLine& line, RoboclawClientOptions options)
    : line_(line), options_(options), start_(std::chrono::steady_clock::now()) {}

void RoboclawClient::log(bool sent, std::uint8_t address, std::uint8_t command, const Bytes& bytes) {
  if (!logger_) return;
  PacketLogEntry e;
  e.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  e.sent = sent;
  e.address = address;
  e.command = command;
  e.bytes = bytes;
  e.meaning = sent ? roboclaw::describe_packet(bytes) : roboclaw::describe_reply(address, command, bytes);
  logger_(e);
}

Result<Bytes> RoboclawClient::receive(std::size_t n, bool until_nul, std::chrono::steady_clock::time_point deadline) {
  Bytes got;
  std::size_t crc_left = 2;  // until_nul: CRC bytes still to come after the NUL
  bool nul_seen = false;
  std::uint8_t buf[64];
  for (;;) {
    const bool done = until_nul ? (nul_seen && crc_left == 0) : got.size() >= n;
    if (done) return got;
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return got;  // short: the caller decides
    // read only what the reply still needs, so a following reply stays in the buffer
    std::size_t want = until_nul ? (nul_seen ? crc_left : 1) : n - got.size();
    if (want > sizeof buf) want = sizeof buf;
    auto r = line_.read(buf, want, left);
    if (!r) return r.error();
    for (std::size_t i = 0; i < *r; ++i) {
      got.push_back(buf[i]);
      if (until_nul) {
        if (nul_seen) --crc_left;
        else if (buf[i] == 0) nul_seen = true;
      }
    }
    if (until_nul && got.size() > 64) return got;  // no firmware string is this long: garbage
  }
}

Result<Bytes> RoboclawClient::transact(const Bytes& packet, std::size_t size,
                                       const std::function<std::string(const Bytes&)>& judge) {
  const std::uint8_t address = packet[0], command = packet[1];
  std::string last = "no reply";
  for (int attempt = 0; attempt <= options_.retries; ++attempt) {
    if (attempt > 0) ++retries_used_;
    line_.flush_input();
    log(true, address, command, packet);
    if (Status w = line_.write(packet.data(), packet.size()); !w) return w.error();
    auto reply = receive(size, size == 0, std::chrono::steady_clock::now() + options_.reply_timeout);
    if (!reply) return reply.error();
    if (!reply->empty()) log(false, address, command, *reply);
    last = judge(*reply);
    if (last.empty()) return *reply;
  }
  return Error::io("controller " + hex_byte(address) + ": " + last + " to " + roboclaw::describe_packet(packet).substr(17) +
                   " after " + std::to_string(options_.retries + 1) +
                   " attempts (is it powered, at this address, in packet-serial mode, at this baud rate?)");
}

Status RoboclawClient::write_transaction(const Bytes& packet) {
  if (options_.dry_run) {  // sent and logged; nothing on the line answers
    line_.flush_input();
    log(true, packet[0], packet[1], packet);
    return line_.write(packet.data(), packet.size());
  }
  auto r = transact(packet, 1, [](const Bytes& reply) -> std::string {
    if (reply.size() == 1 && reply[0] == 0xFF) return "";
    return reply.empty() ? "no reply" : "a reply that is not the 0xFF acknowledgement";
  });
  if (!r) return r.error();
  return ok_status();
}

Result<Bytes> RoboclawClient::read_transaction(std::uint8_t address, roboclaw::Command command, std::size_t size) {
  return transact(roboclaw::read_command(address, command), size, [&](const Bytes& reply) -> std::string {
    const bool complete = size == 0 ? reply.size() >= 3 && reply[reply.size() - 3] == 0 : reply.size() == size;
    if (!complete) return reply.empty() ? "no reply" : "an incomplete reply (" + std::to_string(reply.size()) + " bytes)";
    return roboclaw::check_read_reply(address, command, reply) ? "" : "a reply with a bad CRC";
  });
}

Result<std::string> RoboclawClient::read_firmware(std::uint8_t address) {
  if (options_.dry_run) {
    log(true, address, roboclaw::kReadFirmwareVersion, roboclaw::read_command(address, roboclaw::kReadFirmwareVersion));
    return std::string("dry run: no controller");
  }
  auto r = read_transaction(address, roboclaw::kReadFirmwareVersion, 0);
  if (!r) return r.error();
  return roboclaw::parse_firmware_reply(address, *r);
}

Result<std::pair<std::int32_t, std::int32_t>> RoboclawClient::read_encoders(std::uint8_t address) {
  if (options_.dry_run) return Error::io("dry run: no encoders to read");
  auto r = read_transaction(address, roboclaw::kReadBothEncoders, 10);
  if (!r) return r.error();
  return roboclaw::parse_both_encoders_reply(address, *r);
}

Status RoboclawClient::set_serial_timeout(std::uint8_t address, double seconds) {
  return write_transaction(roboclaw::set_serial_timeout(address, seconds));
}

Status RoboclawClient::reset_encoders(std::uint8_t address) { return write_transaction(roboclaw::reset_encoders(address)); }

Status RoboclawClient::set_encoder(std::uint8_t address, int channel, std::int32_t count) {
  return write_transaction(roboclaw::set_encoder(address, channel, count));
}

Status RoboclawClient::drive_to_position(std::uint8_t address, int channel, const roboclaw::PositionCommand& c) {
  return write_transaction(roboclaw::drive_to_position(address, channel, c, /*replace=*/true));
}

Status RoboclawClient::drive_both_to_position(std::uint8_t address, const roboclaw::PositionCommand& m1,
                                              const roboclaw::PositionCommand& m2) {
  return write_transaction(roboclaw::drive_both_to_position(address, m1, m2, /*replace=*/true));
}

bool RoboclawClient::stop_all(const std::vector<std::uint8_t>& addresses) {
  bool all_written = true;
  // every packet first, so one dead controller does not delay the others' stop
  for (std::uint8_t a : addresses) {
    const Bytes p = roboclaw::stop_both(a);
    log(true, a, roboclaw::kDutyBoth, p);
    if (!line_.write(p.data(), p.size())) all_written = false;
  }
  if (options_.dry_run || line_.lost()) return all_written;
  // drain the acknowledgements briefly, for the log only
  auto acks = receive(addresses.size(), false, std::chrono::steady_clock::now() + std::chrono::milliseconds(5));
  if (acks && !acks->empty() && !addresses.empty()) log(false, addresses.front(), roboclaw::kDutyBoth, *acks);
  return all_written;
}

}  // namespace sinew
