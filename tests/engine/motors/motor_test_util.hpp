#pragma once
// Small motor set-ups for the motor tests: four motors on two controllers
// (0x80 M1/M2, 0x81 M1/M2), the paper's hardware, and short trajectories.
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "motors/playback.hpp"
#include "motors/roboclaw_protocol.hpp"

namespace sinew::testing {

inline std::vector<MotorHardware> four_motors() {
  std::vector<MotorHardware> m(4);
  for (int i = 0; i < 4; ++i) {
    m[i].name = "motor" + std::to_string(i);
    m[i].address = static_cast<std::uint8_t>(0x80 + i / 2);
    m[i].channel = 1 + i % 2;
    m[i].direction = i == 3 ? -1 : 1;
    m[i].min_contraction = -0.005;
    m[i].max_contraction = 0.03;
    m[i].max_speed = 150 / 60.0 * 2 * M_PI * m[i].spool_radius;  // 150 rpm at the spool
  }
  return m;
}

// a smooth trajectory from rest: motor i follows a raised sine of amplitude 4 + i mm
inline MotorTrajectory smooth_trajectory(int steps, double dt = 0.033, int motors = 4) {
  MotorTrajectory t;
  t.dt = dt;
  t.controls.resize(steps, motors);
  for (int i = 0; i < motors; ++i) {
    t.motor_names.push_back("motor" + std::to_string(i));
    for (int k = 0; k < steps; ++k) t.controls(k, i) = (0.004 + 0.001 * i) * 0.5 * (1 - std::cos(2 * M_PI * (k + 1) / steps));
  }
  return t;
}

// decoded set-points of a command 65/66/67 packet: (address, channel, command)
struct SentPoint {
  std::uint8_t address;
  int channel;
  roboclaw::PositionCommand command;
};
inline std::vector<SentPoint> decode_position_packet(const std::vector<std::uint8_t>& p) {
  auto one = [&](std::size_t at) {
    roboclaw::PositionCommand c;
    c.acceleration = roboclaw::get_u32(&p[at]);
    c.speed = roboclaw::get_u32(&p[at + 4]);
    c.deceleration = roboclaw::get_u32(&p[at + 8]);
    c.position = static_cast<std::int32_t>(roboclaw::get_u32(&p[at + 12]));
    return c;
  };
  if (p.size() < 2) return {};
  if (p[1] == roboclaw::kBufferedPositionBoth) return {{p[0], 1, one(2)}, {p[0], 2, one(18)}};
  if (p[1] == roboclaw::kBufferedPositionM1) return {{p[0], 1, one(2)}};
  if (p[1] == roboclaw::kBufferedPositionM2) return {{p[0], 2, one(2)}};
  return {};
}

inline bool is_stop_packet(const std::vector<std::uint8_t>& p) {
  return p.size() == 8 && p[1] == roboclaw::kDutyBoth && p[2] == 0 && p[3] == 0 && p[4] == 0 && p[5] == 0;
}

// the emulator runs on its own thread: what no acknowledgement confirms (a write
// to a silent controller, a stop that is not waited for) is checked by polling
template <class Predicate>
bool eventually(Predicate p, std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!p()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace sinew::testing
