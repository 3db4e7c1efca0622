#include "spec/motor_defaults.hpp"

#include "spec/robot_spec.hpp"

#include <algorithm>
#include <cmath>

namespace sinew {

ContractionBounds contraction_bounds_for_cable(double cable_length) {
  const double L = std::max(0.0, cable_length);
  const auto round = [](double v) { return std::round(v * 1e4) / 1e4; };  // 0.1 mm
  ContractionBounds b;
  b.max = std::max(1e-4, round(0.5 * L));
  b.min = round(-0.1 * L);
  return b;
}

double paper_assembly_mass(int motors) { return motors > 0 ? 0.012 + 0.016 * motors : 0.0; }

void follow_motor_count(RobotSpec& spec, int old_motors) {
  const int now = static_cast<int>(spec.motors.size());
  if (now == old_motors) return;
  if (std::abs(spec.motor_mass.mass - paper_assembly_mass(old_motors)) < 1e-9) spec.motor_mass.mass = paper_assembly_mass(now);
  symmetry_where_mirrors(spec);
}

void symmetry_where_mirrors(RobotSpec& spec) {
  const bool mirrors = std::any_of(spec.motors.begin(), spec.motors.end(), [](const MotorSpec& m) { return m.mirror >= 0; });
  for (auto& [name, gait] : spec.gaits)
    if (!mirrors) gait.symmetric = false;
}

RobotSpec new_design_spec(const std::string& name) {
  RobotSpec s;
  s.name = name;
  s.material.youngs_modulus = kPaperFoamModulus;
  s.material.density = kPaperFoamDensity;
  s.ground.friction = kPaperGroundFriction;
  s.ground.stiffness = kPaperGroundStiffness;
  s.motor_mass.mass = paper_assembly_mass(0);
  GaitSpec walk;
  walk.name = "walk";
  walk.symmetric = false;  // until motors have mirror partners
  s.gaits["walk"] = walk;
  return s;
}

}  // namespace sinew
