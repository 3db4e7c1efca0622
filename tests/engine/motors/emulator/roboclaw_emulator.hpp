#pragma once
// A RoboClaw emulator on a pseudo-terminal pair, for the tests and the
// benchmark: the driver opens device() like a real /dev/ttyACM0. One emulator
// answers for several addresses on one line (several controllers sharing a
// bus), checks every write's CRC and stays silent on a bad one, drops a packet
// whose bytes are more than 10 ms apart, answers commands 14, 16, 17, 20, 21,
// 22, 23, 34, 65, 66, 67 and 78 like the Basicmicro manual says, integrates
// buffered position commands (speed, acceleration, deceleration) into encoder
// counts in real time, and implements the serial timeout (command 14): the
// motors stop when the host is silent longer. Faults on request: silence (it
// still executes, it never answers), corrupted replies, and vanishing (its end
// of the pty is closed, like an unplugged USB device).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace sinew::testing {

class RoboclawEmulator {
 public:
  using Clock = std::chrono::steady_clock;
  struct Options {
    std::vector<std::uint8_t> addresses{0x80};
    std::string firmware = "USB Roboclaw 2x7a v4.1.34";
    double duty_speed = 20000;  // [counts/s] at full duty (commands 34)
  };
  // one valid packet as received
  struct Packet {
    Clock::time_point at;
    std::uint8_t address = 0, command = 0;
    std::vector<std::uint8_t> bytes;  // the whole packet, CRC included
  };

  explicit RoboclawEmulator(Options options);
  RoboclawEmulator() : RoboclawEmulator(Options{}) {}
  ~RoboclawEmulator();
  RoboclawEmulator(const RoboclawEmulator&) = delete;
  RoboclawEmulator& operator=(const RoboclawEmulator&) = delete;

  const std::string& device() const { return device_; }

  void set_silent(bool silent) { silent_ = silent; }
  void set_corrupt_replies(bool corrupt) { corrupt_ = corrupt; }
  // closes the emulator's end of the line; returns when it is closed, with the time just before
  Clock::time_point vanish();

  std::vector<Packet> packets() const;
  int bad_crc_packets() const;
  int timed_out_packets() const;
  long bytes_received() const;  // every byte read from the line  // dropped for a gap of more than 10 ms between bytes
  std::int32_t encoder(std::uint8_t address, int channel) const;
  bool moving(std::uint8_t address) const;  // a channel has speed or a target it has not reached
  double serial_timeout(std::uint8_t address) const;  // [s], 0 = off
  int serial_timeouts_fired(std::uint8_t address) const;
  // sets an encoder directly (as if the motor had been turned by hand)
  void set_encoder(std::uint8_t address, int channel, std::int32_t count);

 private:
  struct Channel {
    double position = 0, velocity = 0;  // [counts], [counts/s]
    bool position_mode = false;
    double target = 0, speed = 0, accel = 0, decel = 0;
    double duty = 0;  // [-1, 1] when not in position mode
  };
  struct Controller {
    Channel ch[2];
    double timeout = 0;  // [s]
    Clock::time_point last_valid;
    int timeouts_fired = 0;
    bool stopped_by_timeout = false;
  };

  void run();
  void advance(Clock::time_point now);
  void handle(const std::vector<std::uint8_t>& packet, Clock::time_point now);
  void reply(std::vector<std::uint8_t> bytes, std::uint8_t address, std::uint8_t command, bool with_crc);
  // parses what is in the buffer; returns true while a packet was consumed
  bool parse(Clock::time_point now);

  Options options_;
  int master_ = -1, slave_ = -1;
  std::string device_;
  std::atomic<bool> silent_{false}, corrupt_{false}, quit_{false}, vanish_{false}, vanished_{false};
  Clock::time_point vanished_at_;
  mutable std::mutex mutex_;
  std::map<std::uint8_t, Controller> controllers_;
  std::vector<Packet> packets_;
  int bad_crc_ = 0, timed_out_ = 0;
  long bytes_ = 0;
  std::vector<std::uint8_t> buffer_;
  Clock::time_point last_byte_, last_advance_;
  std::thread thread_;
};

}  // namespace sinew::testing
