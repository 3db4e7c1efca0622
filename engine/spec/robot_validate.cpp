// validate_robot: range and cross-reference checks that need no mesh. Every
// message starts with the JSON path of the offending field, so the same text
// works for a file on disk and for a spec edited in memory.
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <string>
#include <utility>

#include "spec/robot_spec.hpp"

namespace sinew {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string at(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

// first failure wins; every check is a no-op once one has failed
class Checker {
 public:
  bool failed() const { return !message_.empty(); }
  const std::string& message() const { return message_; }

  void fail(const std::string& path, const std::string& reason) {
    if (!failed()) message_ = path + ": " + reason;
  }
  bool finite(const std::string& path, double v) {
    if (failed()) return false;
    if (!std::isfinite(v)) {
      fail(path, "must be a finite number, got " + num(v));
      return false;
    }
    return true;
  }
  void positive(const std::string& path, double v) {
    if (finite(path, v) && !(v > 0)) fail(path, "must be > 0, got " + num(v));
  }
  void non_negative(const std::string& path, double v) {
    if (finite(path, v) && !(v >= 0)) fail(path, "must be >= 0, got " + num(v));
  }
  void at_least(const std::string& path, double v, double lo) {
    if (finite(path, v) && !(v >= lo)) fail(path, "must be >= " + num(lo) + ", got " + num(v));
  }
  // an upper bound for a number that would otherwise overflow the solver or hang it
  void at_most(const std::string& path, double v, double hi, const char* why) {
    if (finite(path, v) && !(v <= hi)) fail(path, "must be <= " + num(hi) + ", got " + num(v) + " (" + why + ")");
  }
  void int_at_most(const std::string& path, long long v, long long hi, const char* why) {
    if (!failed() && v > hi)
      fail(path, "must be <= " + std::to_string(hi) + ", got " + std::to_string(v) + " (" + why + ")");
  }
  void open_interval(const std::string& path, double v, double lo, double hi) {
    if (finite(path, v) && !(v > lo && v < hi))
      fail(path, "must be in (" + num(lo) + ", " + num(hi) + "), got " + num(v));
  }

 private:
  std::string message_;
};

}  // namespace

Status validate_robot(const RobotSpec& spec, BodySource body) {
  Checker c;

  if (spec.version > kRobotFileVersion) {
    c.fail("version", "this file was written by a newer Sinew (version " + std::to_string(spec.version) +
                          "); this build reads version " + std::to_string(kRobotFileVersion));
  } else if (spec.version < 1) {
    c.fail("version", "must be >= 1, got " + std::to_string(spec.version));
  }
  if (spec.name.empty()) c.fail("name", "must not be empty");

  // body
  const BodySpec& b = spec.body;
  const bool has_tet = !b.tet_mesh_path.empty(), has_surface = !b.surface_mesh_path.empty();
  if (has_tet && has_surface) {
    c.fail("body", "expected exactly one of tet_mesh or surface_mesh, got both");
  } else if (!has_tet && !has_surface && body == BodySource::kFiles) {
    c.fail("body", "expected exactly one of tet_mesh or surface_mesh, got neither");
  }
  if (has_surface) {
    c.positive("body.import.unit_scale", b.import_options.unit_scale);
    c.at_most("body.import.unit_scale", b.import_options.unit_scale, 1e3, "file units larger than a kilometre?");
    if (!c.failed() && b.import_options.unit_scale < 1e-9)
      c.fail("body.import.unit_scale", "must be >= 1e-09, got " + num(b.import_options.unit_scale) +
                                           " (0.001 for files in mm, 1e-06 for files in micrometres)");
    const auto axis = b.import_options.up_axis;
    if (axis != UpAxis::kX && axis != UpAxis::kY && axis != UpAxis::kZ)
      c.fail("body.import.up_axis", "expected \"x\", \"y\" or \"z\"");
    c.at_least("body.tetrahedralize.max_radius_edge_ratio", b.tet_options.max_radius_edge_ratio, 1.0);
    c.at_most("body.tetrahedralize.max_radius_edge_ratio", b.tet_options.max_radius_edge_ratio, 1e6,
              "larger bounds mean no bound");
    c.non_negative("body.tetrahedralize.max_volume", b.tet_options.max_volume);
    c.at_most("body.tetrahedralize.max_volume", b.tet_options.max_volume, 1e9, "0 means no bound");
  }

  // material
  c.positive("material.youngs_modulus", spec.material.youngs_modulus);
  c.at_most("material.youngs_modulus", spec.material.youngs_modulus, 1e12, "stiffer than diamond; check the unit, Pa");
  c.open_interval("material.poisson_ratio", spec.material.poisson_ratio, -1.0, 0.5);
  c.positive("material.density", spec.material.density);
  c.at_most("material.density", spec.material.density, 1e5, "denser than any material; check the unit, kg/m^3");
  c.non_negative("material.damping", spec.material.damping);
  c.at_most("material.damping", spec.material.damping, 1e9, "check the unit, Pa s (foams: about 1-1000)");

  // markers: named, distinct, finite
  for (size_t i = 0; i < spec.markers.size(); ++i) {
    const MarkerSpec& m = spec.markers[i];
    const std::string p = at("markers", i);
    if (m.name.empty()) c.fail(p + ".name", "must not be empty");
    for (size_t k = 0; k < i; ++k)
      if (!m.name.empty() && spec.markers[k].name == m.name)
        c.fail(p + ".name", "\"" + m.name + "\" is also the name of " + at("markers", k) + "; marker names must be distinct");
    for (int a = 0; a < 3; ++a)
      if (c.finite(p + ".position[" + std::to_string(a) + "]", m.position[a]) && std::abs(m.position[a]) > 1e3)
        c.fail(p + ".position[" + std::to_string(a) + "]", "must be within +-1000 m, got " + num(m.position[a]));
  }

  // motor mass
  c.non_negative("motor_mass.mass", spec.motor_mass.mass);
  c.at_most("motor_mass.mass", spec.motor_mass.mass, 1e4, "check the unit, kg");
  for (size_t i = 0; i < spec.motor_mass.nodes.size(); ++i) {
    const int n = spec.motor_mass.nodes[i];
    if (n < 0) c.fail(at("motor_mass.nodes", i), "node index must be >= 0, got " + std::to_string(n));
    for (size_t k = 0; k < i; ++k) {
      if (spec.motor_mass.nodes[k] == n)
        c.fail(at("motor_mass.nodes", i), "node " + std::to_string(n) + " is listed twice (also at " +
                                              at("motor_mass.nodes", k) + ")");
    }
  }
  c.non_negative("motor_mass.top_band", spec.motor_mass.top_band);
  c.at_most("motor_mass.top_band", spec.motor_mass.top_band, 1e3, "check the unit, m");

  // cables
  std::map<std::string, size_t> cable_names;
  for (size_t i = 0; i < spec.cables.size(); ++i) {
    const CableSpec& cable = spec.cables[i];
    const std::string p = at("cables", i);
    if (cable.name.empty()) {
      c.fail(p + ".name", "must not be empty");
    } else if (auto [it, inserted] = cable_names.emplace(cable.name, i); !inserted) {
      c.fail(p + ".name", "duplicate cable name " + quoted(cable.name) + " (also used by " +
                              at("cables", it->second) + ")");
    }
    c.positive(p + ".stiffness", cable.stiffness);
    c.at_most(p + ".stiffness", cable.stiffness, 1e9, "check the unit, N/m");
    if (cable.assembly_length) {
      c.positive(p + ".assembly_length", *cable.assembly_length);
      c.at_most(p + ".assembly_length", *cable.assembly_length, 1e3, "check the unit, m");
    }
    if (cable.points.size() < 2) {
      c.fail(p + ".points", "a cable needs at least 2 points, got " + std::to_string(cable.points.size()));
    }
    for (size_t k = 0; k < cable.points.size(); ++k) {
      const CablePoint& pt = cable.points[k];
      const std::string pp = at(p + ".points", k);
      if (pt.triangle < 0)
        c.fail(pp + ".triangle", "triangle index must be >= 0, got " + std::to_string(pt.triangle));
      double sum = 0;
      for (size_t a = 0; a < 3; ++a) {
        const double w = pt.barycentric[a];
        const std::string bp = at(pp + ".barycentric", a);
        if (!c.finite(bp, w)) break;
        if (w < -1e-9 || w > 1 + 1e-9) c.fail(bp, "must be in [0, 1], got " + num(w));
        sum += w;
      }
      if (!c.failed() && std::abs(sum - 1.0) > 1e-6)
        c.fail(pp + ".barycentric", "expected 3 numbers summing to 1, got sum " + num(sum));
    }
  }

  // motors
  const size_t n_cables = spec.cables.size(), n_motors = spec.motors.size();
  std::map<std::string, size_t> motor_names;
  std::map<int, size_t> cable_owner;  // cable index -> motor index driving it
  for (size_t i = 0; i < n_motors; ++i) {
    const MotorSpec& m = spec.motors[i];
    const std::string p = at("motors", i);
    if (m.name.empty()) {
      c.fail(p + ".name", "must not be empty");
    } else if (auto [it, inserted] = motor_names.emplace(m.name, i); !inserted) {
      c.fail(p + ".name", "duplicate motor name " + quoted(m.name) + " (also used by " +
                              at("motors", it->second) + ")");
    }
    if (m.cables.empty()) c.fail(p + ".cables", "a motor must drive at least one cable");
    for (size_t k = 0; k < m.cables.size(); ++k) {
      const int ci = m.cables[k];
      const std::string cp = at(p + ".cables", k);
      if (ci < 0 || static_cast<size_t>(ci) >= n_cables) {
        c.fail(cp, "cable " + std::to_string(ci) + " does not exist (the file has " + std::to_string(n_cables) +
                       (n_cables == 1 ? " cable)" : " cables)"));
        continue;
      }
      auto [it, inserted] = cable_owner.emplace(ci, i);
      if (!inserted) {
        const std::string cname = quoted(spec.cables[static_cast<size_t>(ci)].name);
        if (it->second == i) {
          c.fail(cp, "cable " + std::to_string(ci) + " (" + cname + ") is listed twice for this motor");
        } else {
          c.fail(cp, "cable " + std::to_string(ci) + " (" + cname + ") is already driven by " +
                         at("motors", it->second) + " (" + quoted(spec.motors[it->second].name) +
                         "); a cable can belong to only one motor");
        }
      }
    }
    c.positive(p + ".spool_radius", m.spool_radius);
    c.at_most(p + ".spool_radius", m.spool_radius, 10.0, "check the unit, m");
    for (const auto& [key, v] : {std::pair{".min_contraction", m.min_contraction}, {".max_contraction", m.max_contraction}})
      if (c.finite(p + key, v) && std::abs(v) > 1e3) c.fail(p + key, "must be within +-1000 m, got " + num(v));
    if (c.finite(p + ".min_contraction", m.min_contraction) && c.finite(p + ".max_contraction", m.max_contraction) &&
        m.min_contraction > m.max_contraction) {
      c.fail(p + ".min_contraction", "must be <= max_contraction, got min " + num(m.min_contraction) + " > max " +
                                         num(m.max_contraction));
    }
    if (m.mirror != -1) {
      if (m.mirror < 0 || static_cast<size_t>(m.mirror) >= n_motors) {
        c.fail(p + ".mirror", "motor " + std::to_string(m.mirror) + " does not exist (the file has " +
                                  std::to_string(n_motors) + (n_motors == 1 ? " motor)" : " motors)"));
      } else if (static_cast<size_t>(m.mirror) == i) {
        c.fail(p + ".mirror", "a motor cannot mirror itself");
      } else {
        const MotorSpec& partner = spec.motors[static_cast<size_t>(m.mirror)];
        if (partner.mirror != static_cast<int>(i)) {
          c.fail(p + ".mirror", "mirrors must be reciprocal: this is motor " + std::to_string(i) + " and mirrors motor " +
                                    std::to_string(m.mirror) + ", but motor " + std::to_string(m.mirror) + "'s mirror is " +
                                    (partner.mirror == -1 ? std::string("none") : std::to_string(partner.mirror)));
        }
      }
    }
  }

  // motor hardware: addresses, channels, and one motor per (address, channel)
  std::map<std::pair<int, int>, size_t> wiring;
  for (size_t i = 0; i < n_motors; ++i) {
    const MotorHardwareSpec& h = spec.motors[i].hardware;
    const std::string p = at("motors", i) + ".hardware";
    const int address = motor_address(spec, i), channel = motor_channel(spec, i);
    if (address < 0x80 || address > 0x87) {
      c.fail(p + ".address", "RoboClaw packet-serial addresses are 128..135 (0x80..0x87), got " + std::to_string(address) +
                                 (h.address ? "" : " (the default for this motor index: give an address explicitly)"));
    }
    if (channel != 1 && channel != 2) c.fail(p + ".channel", "expected 1 (M1) or 2 (M2), got " + std::to_string(channel));
    if (!c.failed()) {
      auto [it, inserted] = wiring.emplace(std::make_pair(address, channel), i);
      if (!inserted)
        c.fail(p, "controller " + std::to_string(address) + " channel " + std::to_string(channel) + " already drives " +
                      at("motors", it->second) + " (" + quoted(spec.motors[it->second].name) +
                      "); give each motor its own address and channel");
    }
    c.positive(p + ".counts_per_revolution", h.counts_per_revolution);
    if (h.direction != 1 && h.direction != -1)
      c.fail(p + ".direction", "expected 1 or -1, got " + std::to_string(h.direction));
    c.positive(p + ".max_speed_rpm", h.max_speed_rpm);
  }

  // serial line
  if (spec.serial.port.empty()) c.fail("serial.port", "must not be empty");
  if (spec.serial.baud < 1200 || spec.serial.baud > 4000000)
    c.fail("serial.baud", "expected a baud rate such as 38400 or 115200, got " + std::to_string(spec.serial.baud));
  if (c.finite("serial.timeout", spec.serial.timeout) && !(spec.serial.timeout >= 0 && spec.serial.timeout <= 25.5))
    c.fail("serial.timeout", "must be in [0, 25.5] seconds (RoboClaw command 14 counts tenths up to 255), got " +
                                 num(spec.serial.timeout));

  // ground
  c.non_negative("ground.friction", spec.ground.friction);
  c.at_most("ground.friction", spec.ground.friction, 1e9, "check the unit, 1/m");
  c.non_negative("ground.coulomb_friction", spec.ground.coulomb_friction);
  c.at_most("ground.coulomb_friction", spec.ground.coulomb_friction, 100.0, "a dimensionless coefficient, typically 0.2-1.5");
  c.positive("ground.coulomb_slip_speed", spec.ground.coulomb_slip_speed);
  c.at_most("ground.coulomb_slip_speed", spec.ground.coulomb_slip_speed, 1.0, "check the unit, m/s");
  c.non_negative("ground.stiffness", spec.ground.stiffness);
  c.at_most("ground.stiffness", spec.ground.stiffness, 1e12, "check the unit, N/m");
  c.open_interval("ground.incline_deg", spec.ground.incline_deg, -90.0, 90.0);

  // simulation
  const SimulationSpec& s = spec.simulation;
  if (c.finite("simulation.time_step", s.time_step) && !(s.time_step > 0 && s.time_step <= 1))
    c.fail("simulation.time_step", "must be in (0, 1] seconds, got " + num(s.time_step));
  if (s.steps < 1) c.fail("simulation.steps", "must be >= 1, got " + std::to_string(s.steps));
  c.int_at_most("simulation.steps", s.steps, 1000000, "a million steps is hours of motion");
  c.non_negative("simulation.gravity", s.gravity);
  c.at_most("simulation.gravity", s.gravity, 1e3, "a hundred g; check the unit, m/s^2");
  if (s.max_newton_iterations < 1)
    c.fail("simulation.max_newton_iterations", "must be >= 1, got " + std::to_string(s.max_newton_iterations));
  c.int_at_most("simulation.max_newton_iterations", s.max_newton_iterations, 1000,
                "Newton converges in tens of iterations or not at all");
  c.positive("simulation.newton_tolerance", s.newton_tolerance);
  c.at_most("simulation.newton_tolerance", s.newton_tolerance, 1.0, "it is relative to the robot's weight");

  if (c.failed()) return Error::invalid(c.message());
  return validate_gaits(spec.gaits);
}

namespace {

// checks the ranges of a gait's fields (the visitor of visit_gait_fields)
class GaitChecker {
 public:
  GaitChecker(Checker& c, std::string path, const GaitSpec& gait) : c_(c), path_(std::move(path)), gait_(gait) {}

  void operator()(const char*, const std::string&) {}
  void operator()(const char*, bool) {}
  void operator()(const char*, bool, const char*, const char*) {}
  void operator()(const char* key, int v, int lo, int hi) {
    if (!c_.failed() && (v < lo || v > hi))
      c_.fail(sub(key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  }
  void operator()(const char* key, double v, double lo, double hi) {
    if (c_.finite(sub(key), v) && !(v >= lo && v <= hi))
      c_.fail(sub(key), "must be in [" + num(lo) + ", " + num(hi) + "], got " + num(v));
  }
  void operator()(const char* key, ControlMode m) {
    if (m != ControlMode::kContraction && m != ControlMode::kTension)
      c_.fail(sub(key), "expected \"contraction\" or \"tension\"");
  }
  void operator()(const char* key, const TargetPath& t) {
    using K = TargetPath::Kind;
    if (t.kind != K::kLine && t.kind != K::kArc && t.kind != K::kPolyline)
      c_.fail(sub(key) + ".type", "expected \"line\", \"arc\" or \"polyline\"");
    GaitChecker target(c_, sub(key), gait_);
    visit_target_fields(target, t);
  }
  void operator()(const char* key, const std::vector<Eigen::Vector2d>& points) {
    if (points.size() < 2) c_.fail(sub(key), "expected at least two [x, z] points (metres, from the rest COM)");
    for (size_t i = 0; i < points.size(); ++i)
      if (!points[i].allFinite()) c_.fail(at(sub(key), i), "not finite");
  }
  void operator()(const char* key, const std::map<std::string, std::vector<double>>& keyframes) {
    for (const auto& [motor, values] : keyframes) {
      const std::string p = sub(key) + "." + motor;
      if (values.size() != static_cast<size_t>(gait_.timing.keyframes))
        c_.fail(p, "expected an array of " + std::to_string(gait_.timing.keyframes) + " numbers (one per keyframe)");
      for (size_t i = 0; i < values.size(); ++i) c_.finite(at(p, i), values[i]);
    }
  }

 private:
  std::string sub(const char* key) const { return path_ + "." + key; }
  Checker& c_;
  std::string path_;
  const GaitSpec& gait_;
};

}  // namespace

Status validate_gait(const GaitSpec& gait, const std::string& path) {
  Checker c;
  GaitChecker check(c, path, gait);
  visit_gait_fields(check, gait);
  if (c.failed()) return Error::invalid(c.message());
  return ok_status();
}

Status validate_gaits(const std::map<std::string, GaitSpec>& gaits) {
  Checker c;
  for (const auto& [name, g] : gaits) {
    const std::string path = "gaits." + name;
    if (name.empty()) c.fail("gaits", "a gait's name must not be empty");
    if (g.name != name) c.fail(path, "the gait is named " + quoted(g.name) + "; a gait's name is its key");
    if (c.failed()) break;
    if (Status st = validate_gait(g, path); !st) return st;
    if (!g.warm_start.empty() && !gaits.count(g.warm_start))
      c.fail(path + ".warm_start", "no gait named " + quoted(g.warm_start));
  }
  if (c.failed()) return Error::invalid(c.message());
  return ok_status();
}

}  // namespace sinew
