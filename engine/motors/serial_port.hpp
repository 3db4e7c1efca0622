#pragma once
// The byte line the RoboClaw driver talks over. SerialPort is a thin POSIX
// termios backend (raw mode, configurable baud, non-blocking reads with poll()
// timeouts); the same interface is implemented by the dry-run sink and, in the
// tests, by a real pseudo-terminal with an emulated controller on the other end.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/result.hpp"

namespace sinew {

class SerialLine {
 public:
  virtual ~SerialLine() = default;
  // writes every byte or fails; a vanished device is an Error whose message says so
  virtual Status write(const std::uint8_t* data, std::size_t size) = 0;
  // reads up to `size` bytes, waiting at most `timeout` for the first; 0 bytes = timed out
  virtual Result<std::size_t> read(std::uint8_t* data, std::size_t size, std::chrono::microseconds timeout) = 0;
  // drops bytes received and not read yet (stale replies before a retry)
  virtual void flush_input() = 0;
  // waits up to `timeout` and returns false as soon as the device is gone (hang-up, error)
  virtual bool wait_alive(std::chrono::microseconds timeout) = 0;
  // true once a read, write or wait found the device gone; it never comes back
  virtual bool lost() const = 0;
  virtual std::string name() const = 0;
};

struct SerialOptions {
  int baud = 115200;  // one of the standard rates 1200 .. 4000000 (USB-serial devices ignore it)
};

class SerialPort final : public SerialLine {
 public:
  // opens `device` (O_NOCTTY, raw 8N1, no flow control); the error names the
  // device and what to try (does it exist, permissions, the dialout group)
  static Result<std::unique_ptr<SerialPort>> open(const std::string& device, const SerialOptions& options = {});
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  Status write(const std::uint8_t* data, std::size_t size) override;
  Result<std::size_t> read(std::uint8_t* data, std::size_t size, std::chrono::microseconds timeout) override;
  void flush_input() override;
  bool wait_alive(std::chrono::microseconds timeout) override;
  bool lost() const override { return lost_; }
  std::string name() const override { return device_; }

 private:
  SerialPort(int fd, std::string device) : fd_(fd), device_(std::move(device)) {}
  Error vanished(const std::string& what);
  int fd_ = -1;
  std::string device_;
  bool lost_ = false;
};

// The dry-run line: accepts every write and never answers. The driver, told it
// runs dry, does not wait for replies; the packets are recorded here with time.
class DryRunLine final : public SerialLine {
 public:
  struct Packet {
    double time = 0;  // [s] since the line was made
    std::vector<std::uint8_t> bytes;
  };
  DryRunLine();
  Status write(const std::uint8_t* data, std::size_t size) override;
  Result<std::size_t> read(std::uint8_t*, std::size_t, std::chrono::microseconds) override { return std::size_t{0}; }
  void flush_input() override {}
  bool wait_alive(std::chrono::microseconds timeout) override;
  bool lost() const override { return false; }
  std::string name() const override { return "dry run (no device)"; }
  const std::vector<Packet>& packets() const { return packets_; }

 private:
  std::chrono::steady_clock::time_point start_;
  std::vector<Packet> packets_;
};

}  // namespace sinew
