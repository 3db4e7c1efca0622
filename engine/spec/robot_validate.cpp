// validate_robot: what relates fields to each other (cross references, counts, sums,
// the controller wiring), after the ranges every field declares (check_fields over the
// field lists of spec/robot_spec.hpp). Every message starts with the JSON path of the
// offending field, so the same text works for a file on disk and for a spec in memory.
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "common/json_archive.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

namespace {

std::string num(double v) { return format_number(v); }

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
 private:
  std::string message_;
};

Status gaits_cross_checks(const std::map<std::string, GaitSpec>& gaits);  // below

}  // namespace

Status validate_robot(const RobotSpec& spec, BodySource body) {
  Checker c;

  if (spec.version > kRobotFileVersion) {
    c.fail("version", "this file was written by a newer Sinew (version " + std::to_string(spec.version) +
                          "); this build reads version " + std::to_string(kRobotFileVersion));
  } else if (spec.version < 1) {
    c.fail("version", "must be >= 1, got " + std::to_string(spec.version));
  }
  if (c.failed()) return Error::invalid(c.message());
  if (Status st = check_fields(spec); !st) return st;

  // body: one mesh source
  const BodySpec& b = spec.body;
  const bool has_tet = !b.tet_mesh_path.empty(), has_surface = !b.surface_mesh_path.empty();
  if (has_tet && has_surface) {
    c.fail("body", "expected exactly one of tet_mesh or surface_mesh, got both");
  } else if (!has_tet && !has_surface && body == BodySource::kFiles) {
    c.fail("body", "expected exactly one of tet_mesh or surface_mesh, got neither");
  }

  // markers: distinct names
  for (size_t i = 0; i < spec.markers.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (spec.markers[k].name == spec.markers[i].name)
        c.fail(at("markers", i) + ".name", "\"" + spec.markers[i].name + "\" is also the name of " + at("markers", k) +
                                               "; marker names must be distinct");

  // motor mass: each node once
  for (size_t i = 0; i < spec.motor_mass.nodes.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (spec.motor_mass.nodes[k] == spec.motor_mass.nodes[i])
        c.fail(at("motor_mass.nodes", i), "node " + std::to_string(spec.motor_mass.nodes[i]) + " is listed twice (also at " +
                                              at("motor_mass.nodes", k) + ")");

  // cables: distinct names, at least two points, barycentric weights
  std::map<std::string, size_t> cable_names;
  for (size_t i = 0; i < spec.cables.size(); ++i) {
    const CableSpec& cable = spec.cables[i];
    const std::string p = at("cables", i);
    if (auto [it, inserted] = cable_names.emplace(cable.name, i); !inserted)
      c.fail(p + ".name", "duplicate cable name " + quoted(cable.name) + " (also used by " + at("cables", it->second) + ")");
    if (cable.points.size() < 2)
      c.fail(p + ".points", "a cable needs at least 2 points, got " + std::to_string(cable.points.size()));
    for (size_t k = 0; k < cable.points.size(); ++k) {
      const CablePoint& pt = cable.points[k];
      const std::string pp = at(p + ".points", k);
      if (pt.position) {
        for (size_t a = 0; a < 3; ++a) c.finite(at(pp + ".position", a), (*pt.position)[a]);
        continue;
      }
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
    if (auto [it, inserted] = motor_names.emplace(m.name, i); !inserted)
      c.fail(p + ".name", "duplicate motor name " + quoted(m.name) + " (also used by " + at("motors", it->second) + ")");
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
    if (m.min_contraction > m.max_contraction) {
      c.fail(p + ".min_contraction", "must be <= max_contraction, got min " + num(m.min_contraction) + " > max " +
                                         num(m.max_contraction));
    }
    if (m.mirror != -1) {
      if (static_cast<size_t>(m.mirror) >= n_motors) {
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

  // motor hardware: addresses and channels (their defaults depend on the motor's index), one motor per pair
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
    if (h.direction != 1 && h.direction != -1)
      c.fail(p + ".direction", "expected 1 or -1, got " + std::to_string(h.direction));
  }

  if (c.failed()) return Error::invalid(c.message());
  return gaits_cross_checks(spec.gaits);  // their ranges: check_fields(spec) above
}

namespace {

// what relates a gait's fields to each other (its ranges are check_fields')
Status gait_cross_checks(const GaitSpec& gait, const std::string& path) {
  Checker c;
  const std::string target = path + ".target";
  if (gait.target.kind == TargetPath::Kind::kPolyline && gait.target.polyline.size() < 2)
    c.fail(target + ".points", "expected at least two [x, z] points (metres, from the rest COM)");
  for (const auto& [motor, values] : gait.initial_keyframes)
    if (values.size() != static_cast<size_t>(gait.timing.keyframes))
      c.fail(path + ".initial_keyframes." + motor,
             "expected an array of " + std::to_string(gait.timing.keyframes) + " numbers (one per keyframe)");
  if (c.failed()) return Error::invalid(c.message());
  return ok_status();
}

// the gaits of a robot whose fields check_fields has checked already
Status gaits_cross_checks(const std::map<std::string, GaitSpec>& gaits) {
  Checker c;
  for (const auto& [name, g] : gaits) {
    const std::string path = "gaits." + name;
    if (name.empty()) c.fail("gaits", "a gait's name must not be empty");
    if (g.name != name) c.fail(path, "the gait is named " + quoted(g.name) + "; a gait's name is its key");
    if (c.failed()) break;
    if (Status st = gait_cross_checks(g, path); !st) return st;
    if (!g.warm_start.empty() && !gaits.count(g.warm_start))
      c.fail(path + ".warm_start", "no gait named " + quoted(g.warm_start));
  }
  if (c.failed()) return Error::invalid(c.message());
  return ok_status();
}

}  // namespace

Status validate_gait(const GaitSpec& gait, const std::string& path) {
  if (Status st = check_fields(gait, path); !st) return st;
  return gait_cross_checks(gait, path);
}

Status validate_gaits(const std::map<std::string, GaitSpec>& gaits) {
  for (const auto& [name, g] : gaits)
    if (Status st = check_fields(g, "gaits." + name); !st) return st;
  return gaits_cross_checks(gaits);
}

}  // namespace sinew
