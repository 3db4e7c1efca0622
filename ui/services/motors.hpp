#pragma once
// The motors service: the motor session made for the design's wiring on Connect.
#include <cstdint>
#include <memory>
#include <string>

namespace sinew {
class MotorSession;
}

namespace sinew::ui {

// the motors: a session made for the design's wiring on Connect
struct Motors {
  Motors();
  ~Motors();
  std::unique_ptr<MotorSession> session;
  std::uint64_t revision = 0;  // of the design the session was made for
  std::string port;
  int baud = 115200, cycles = 2;
  bool dry_run = false;
  void stop();  // every motor, now
};

}  // namespace sinew::ui
