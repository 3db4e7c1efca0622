#pragma once
// From a motor's contracted length u [m] to its controller's encoder counts,
// with every value checked against the motor's limits before any packet could
// carry it: theta = u / r (paper II-B), counts = sign * theta / (2 pi) * counts
// per output revolution.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/result.hpp"

namespace sinew {

struct RobotSpec;

struct MotorHardware {
  std::string name;                      // the robot's motor name, for messages
  std::uint8_t address = 0x80;           // RoboClaw packet-serial address, 0x80 .. 0x87
  int channel = 1;                       // M1 or M2
  double counts_per_revolution = 3576;   // encoder counts per output-shaft revolution
                                         // (Pololu 298:1 micro metal gearmotor, 12 CPR motor encoder: 12 x 298)
  int direction = 1;                     // +1 or -1: which way winds the cable in
  double spool_radius = 0.005;           // [m]
  double min_contraction = -0.005;       // [m] limits on u
  double max_contraction = 0.03;         // [m]
  double max_speed = 0.05;               // [m/s] limit on |du/dt|
};

// every motor of a robot file with its wiring, spool and limits (MotorSpec + its hardware);
// max_speed is the output shaft's max_speed_rpm as cable speed at the spool
std::vector<MotorHardware> motors_from_robot(const RobotSpec& spec);

// the encoder range [lo, hi] the contraction limits allow, and the speed limit in counts per second
std::pair<std::int32_t, std::int32_t> count_limits(const MotorHardware& motor);
double max_counts_per_second(const MotorHardware& motor);

// encoder counts for contracted length u; an error (never a value) for NaN, infinity
// or a u outside the motor's limits
Result<std::int32_t> contraction_to_counts(const MotorHardware& motor, double contraction, const std::string& name);

// the cable speed [m/s] needed to go from u0 to u1 in dt, checked against max_speed
Status check_speed(const MotorHardware& motor, double u0, double u1, double dt, const std::string& name);

// contracted length [m] for encoder counts (to report tracking errors)
double counts_to_contraction(const MotorHardware& motor, std::int32_t counts);

}  // namespace sinew
