#include "motors/motor_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

std::string mm(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3f mm", v * 1e3);
  return b;
}

}  // namespace

Result<std::int32_t> contraction_to_counts(const MotorHardware& m, double u, const std::string& name) {
  if (!std::isfinite(u))
    return Error::invalid("motor " + name + ": contracted length is not a number; playback stopped, nothing sent");
  if (u < m.min_contraction || u > m.max_contraction)
    return Error::invalid("motor " + name + ": contracted length " + mm(u) + " is outside its limits [" +
                          mm(m.min_contraction) + ", " + mm(m.max_contraction) + "]; playback stopped, nothing sent");
  if (!(m.spool_radius > 0) || !(m.counts_per_revolution > 0))
    return Error::invalid("motor " + name + ": spool radius and counts per revolution must be positive");
  const double theta = u / m.spool_radius;  // u = r theta
  const double counts = m.direction * theta / (2 * M_PI) * m.counts_per_revolution;
  if (std::abs(counts) > 2.0e9) return Error::invalid("motor " + name + ": encoder target out of range");
  return static_cast<std::int32_t>(std::lround(counts));
}

Status check_speed(const MotorHardware& m, double u0, double u1, double dt, const std::string& name) {
  if (!(dt > 0)) return Error::invalid("motor " + name + ": the time step must be positive");
  const double v = std::abs(u1 - u0) / dt;
  if (!std::isfinite(v) || v > m.max_speed)
    return Error::invalid("motor " + name + ": the trajectory needs " + mm(v) + "/s of cable, beyond its limit of " +
                          mm(m.max_speed) + "/s; playback stopped, nothing sent");
  return ok_status();
}

std::vector<MotorHardware> motors_from_robot(const RobotSpec& spec) {
  std::vector<MotorHardware> out;
  for (size_t i = 0; i < spec.motors.size(); ++i) {
    const MotorSpec& m = spec.motors[i];
    MotorHardware h;
    h.name = m.name;
    h.address = static_cast<std::uint8_t>(motor_address(spec, i));
    h.channel = motor_channel(spec, i);
    h.counts_per_revolution = m.hardware.counts_per_revolution;
    h.direction = m.hardware.direction;
    h.spool_radius = m.spool_radius;
    h.min_contraction = m.min_contraction;
    h.max_contraction = m.max_contraction;
    h.max_speed = m.hardware.max_speed_rpm / 60.0 * 2 * M_PI * m.spool_radius;  // u = r theta
    out.push_back(h);
  }
  return out;
}

std::pair<std::int32_t, std::int32_t> count_limits(const MotorHardware& m) {
  const double a = m.direction * m.min_contraction / m.spool_radius / (2 * M_PI) * m.counts_per_revolution;
  const double b = m.direction * m.max_contraction / m.spool_radius / (2 * M_PI) * m.counts_per_revolution;
  return {static_cast<std::int32_t>(std::lround(std::min(a, b))), static_cast<std::int32_t>(std::lround(std::max(a, b)))};
}

double max_counts_per_second(const MotorHardware& m) {
  return m.max_speed / m.spool_radius / (2 * M_PI) * m.counts_per_revolution;
}

double counts_to_contraction(const MotorHardware& m, std::int32_t counts) {
  return counts / m.counts_per_revolution * 2 * M_PI * m.spool_radius / m.direction;
}

}  // namespace sinew
