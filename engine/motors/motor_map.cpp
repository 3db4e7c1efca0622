#include "motors/motor_map.hpp"

#include <cmath>
#include <cstdio>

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

double counts_to_contraction(const MotorHardware& m, std::int32_t counts) {
  return counts / m.counts_per_revolution * 2 * M_PI * m.spool_radius / m.direction;
}

}  // namespace sinew
