#pragma once
// A RoboClaw packet-serial client over a SerialLine. Every exchange is a
// transaction: flush stale input, send the packet in one write, wait for the
// reply with a timeout, check its CRC (or the single 0xFF of a write), and
// retry a bounded number of times. A vanished device fails at once, without
// retries. stop_all() never waits for a reply.
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/result.hpp"
#include "motors/roboclaw_protocol.hpp"
#include "motors/serial_port.hpp"

namespace sinew {

struct RoboclawClientOptions {
  std::chrono::microseconds reply_timeout{20000};  // per attempt; a RoboClaw answers in about a millisecond
  int retries = 2;                                 // attempts after the first
  bool dry_run = false;                            // the line never answers: do not wait for replies
};

// one packet sent or one reply received, for --log and the editor's console
struct PacketLogEntry {
  double time = 0;            // [s] since the client was made
  bool sent = true;           // false: a reply
  std::uint8_t address = 0, command = 0;
  roboclaw::Bytes bytes;
  std::string meaning;
};

// the packets as CSV: time_s,direction,address,command,hex,meaning
std::string packet_log_csv(const std::vector<PacketLogEntry>& entries);
// one line for a terminal: "  0.0331 s  tx  0x80  67  80 43 ...  controller 0x80: drive ..."
std::string packet_log_line(const PacketLogEntry& e);

class RoboclawClient {
 public:
  RoboclawClient(SerialLine& line, RoboclawClientOptions options = {});

  // called for every packet sent and every reply received (on the calling thread)
  void set_logger(std::function<void(const PacketLogEntry&)> logger) { logger_ = std::move(logger); }

  Result<std::string> read_firmware(std::uint8_t address);
  Result<std::pair<std::int32_t, std::int32_t>> read_encoders(std::uint8_t address);  // command 78: M1, M2
  Status set_serial_timeout(std::uint8_t address, double seconds);
  Status reset_encoders(std::uint8_t address);
  Status set_encoder(std::uint8_t address, int channel, std::int32_t count);
  Status drive_to_position(std::uint8_t address, int channel, const roboclaw::PositionCommand& c);
  Status drive_both_to_position(std::uint8_t address, const roboclaw::PositionCommand& m1,
                                const roboclaw::PositionCommand& m2);

  // zero duty on both channels of every address, one packet each, without
  // waiting for an answer (acks that arrive are drained and logged); returns
  // false if some packet could not even be written (the line is gone)
  bool stop_all(const std::vector<std::uint8_t>& addresses);

  bool line_lost() const { return line_.lost(); }
  SerialLine& line() { return line_; }
  const RoboclawClientOptions& options() const { return options_; }
  // transactions that needed a retry, and attempts that failed (for reports)
  int retries_used() const { return retries_used_; }

 private:
  // a write: packet -> 0xFF
  Status write_transaction(const roboclaw::Bytes& packet);
  // a read: [address, command] -> data + CRC; `size` bytes, or up to a NUL then 2 CRC bytes if size == 0
  Result<roboclaw::Bytes> read_transaction(std::uint8_t address, roboclaw::Command command, std::size_t size);
  // reads exactly n bytes (or, with until_nul, up to and including a NUL plus 2 more) before the deadline
  Result<roboclaw::Bytes> receive(std::size_t n, bool until_nul, std::chrono::steady_clock::time_point deadline);
  // the one request-reply loop both transactions use: send, read a reply of `size` bytes (0:
  // up to a NUL and a CRC), and retry while `judge` names what is wrong with it ("" accepts it)
  Result<roboclaw::Bytes> transact(const roboclaw::Bytes& packet, std::size_t size,
                                   const std::function<std::string(const roboclaw::Bytes&)>& judge);
  void log(bool sent, std::uint8_t address, std::uint8_t command, const roboclaw::Bytes& bytes);

  SerialLine& line_;
  RoboclawClientOptions options_;
  std::function<void(const PacketLogEntry&)> logger_;
  std::chrono::steady_clock::time_point start_;
  int retries_used_ = 0;
};

}  // namespace sinew
