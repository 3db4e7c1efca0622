// Control sequences (JSON, CSV), trajectory files (JSON) and ParaView animations.
// Over 400 lines because each format has its own reader here; the controls and trajectory
// records move onto field lists and the JSON archive (common/json_archive.hpp) next, as the robot
// file did, and this file then keeps only the CSV and ParaView writers.
#include "io/trajectory_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/atomic_file.hpp"
#include "mesh/mesh_io.hpp"

namespace sinew {

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kTrajectoryFormat = "sinew-trajectory";
constexpr const char* kControlsShape =
    "a controls file is JSON {\"dt\": seconds, \"motors\": [{\"name\": ..., \"u\": [one value per step]}]} "
    "or CSV with the header step,<motor names...>";

// ------------------------------------------------------------ small helpers

void append_number(std::string& out, double v) {
  if (!std::isfinite(v)) {  // JSON has no NaN or infinity
    out += "null";
    return;
  }
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ptr);
}

std::string number_text(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

std::string quoted(const std::string& s) { return Json(s).dump(); }

std::string join_names(const std::vector<std::string>& names) {
  if (names.empty()) return "(none)";
  std::string r;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i) r += ", ";
    r += "'";
    r += names[i];
    r += "'";
  }
  return r;
}

std::string_view trim(std::string_view s) {
  const auto not_space = [](char c) { return c != ' ' && c != '\t' && c != '\r' && c != '\n'; };
  while (!s.empty() && !not_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && !not_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

bool parse_double(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(out);
}

bool parse_int(std::string_view s, long long& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// thrown by the JSON readers below, caught at the public functions
struct ParseFailure {
  std::string message;
};

[[noreturn]] void fail(const std::string& message) { throw ParseFailure{message}; }

std::string key_path(const std::string& base, const std::string& key) { return base.empty() ? key : base + "." + key; }
std::string index_path(const std::string& base, size_t i) { return base + "[" + std::to_string(i) + "]"; }

Json parse_json_text(const std::string& text, const std::string& source, const char* what_to_try) {
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {  // parse errors, and numbers too large for a double
    std::string m = source;
    m += ": not valid JSON (";
    m += e.what();
    m += "); ";
    m += what_to_try;
    fail(m);
  }
}

const Json& member(const Json& obj, const std::string& key, const std::string& base, const std::string& source) {
  auto it = obj.find(key);
  if (it == obj.end()) fail(source + ": " + key_path(base, key) + " is missing");
  return *it;
}

double finite_number(const Json& v, const std::string& path, const std::string& source) {
  if (!v.is_number()) fail(source + ": " + path + ": expected a number, got " + v.type_name());
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(source + ": " + path + ": must be a finite number");
  return d;
}

// a number, or null for a value that was not finite when written
double number_or_null(const Json& v, const std::string& path, const std::string& source) {
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!v.is_number()) fail(source + ": " + path + ": expected a number, got " + v.type_name());
  return v.get<double>();
}

int integer(const Json& v, const std::string& path, const std::string& source, int min_value = 0) {
  if (!v.is_number_integer()) fail(source + ": " + path + ": expected an integer, got " + v.dump());
  const auto i = v.get<std::int64_t>();
  if (i < min_value || i > std::numeric_limits<int>::max())
    fail(source + ": " + path + ": " + std::to_string(i) + " is out of range");
  return static_cast<int>(i);
}

const Json& array_of(const Json& v, const std::string& path, const std::string& source) {
  if (!v.is_array()) fail(source + ": " + path + ": expected an array, got " + v.type_name());
  return v;
}

const char* mode_name(ControlMode m) { return m == ControlMode::kTension ? "tension" : "contraction"; }

}  // namespace

// ------------------------------------------------------------ controls

int ControlSequence::length() const {
  size_t n = 0;
  for (const auto& v : values) n = std::max(n, v.size());
  return static_cast<int>(n);
}

Result<ControlSequence> parse_controls_json(const std::string& text, const std::string& source) {
  try {
    const Json root = parse_json_text(text, source, kControlsShape);
    if (!root.is_object()) fail(source + ": expected a JSON object, got " + root.type_name() + "; " + kControlsShape);
    const Json* c = &root;
    std::string base;
    if (auto it = root.find("controls"); it != root.end()) {  // an optimization result wraps its controls
      if (!it->is_object())
        fail(source + ": controls: expected an object, got " + std::string(it->type_name()) + "; " + kControlsShape);
      c = &*it;
      base = "controls";
    } else if (!root.contains("motors")) {
      fail(source + ": has neither a 'motors' array nor a 'controls' object; " + kControlsShape);
    }

    ControlSequence seq;
    {
      const std::string p = key_path(base, "dt");
      if (!c->contains("dt"))
        fail(source + ": " + p + " is missing: add the time step the controls were made for, e.g. \"dt\": 0.033");
      const double dt = finite_number((*c)["dt"], p, source);
      if (dt <= 0) fail(source + ": " + p + ": the time step must be positive, got " + number_text(dt));
      seq.dt = dt;
    }
    if (auto it = c->find("mode"); it != c->end()) {
      const std::string p = key_path(base, "mode");
      if (!it->is_string()) fail(source + ": " + p + ": expected \"contraction\" or \"tension\", got " + it->dump());
      const std::string m = it->get<std::string>();
      if (m == "contraction") seq.mode = ControlMode::kContraction;
      else if (m == "tension") seq.mode = ControlMode::kTension;
      else fail(source + ": " + p + ": unknown control mode \"" + m + "\"; use \"contraction\" or \"tension\"");
    }

    const std::string mp = key_path(base, "motors");
    const Json& motors = array_of(member(*c, "motors", base, source), mp, source);
    std::set<std::string> seen;
    for (size_t i = 0; i < motors.size(); ++i) {
      const std::string p = index_path(mp, i);
      const Json& m = motors[i];
      if (!m.is_object())
        fail(source + ": " + p + ": expected an object {\"name\": ..., \"u\": [...]}, got " + m.type_name());
      const Json& name = member(m, "name", p, source);
      if (!name.is_string() || name.get<std::string>().empty())
        fail(source + ": " + p + ".name: expected the motor's name as a non-empty string, got " + name.dump());
      const std::string n = name.get<std::string>();
      if (!seen.insert(n).second) fail(source + ": " + p + ".name: motor '" + n + "' is listed twice; keep one entry");
      const Json& u = array_of(member(m, "u", p, source), p + ".u", source);
      if (u.empty()) fail(source + ": " + p + ".u: motor '" + n + "' has no values; give at least one (one per step)");
      std::vector<double> vals;
      vals.reserve(u.size());
      for (size_t k = 0; k < u.size(); ++k) vals.push_back(finite_number(u[k], index_path(p + ".u", k), source));
      std::vector<double> post;
      if (auto it = m.find("u_post"); it != m.end()) {
        const Json& up = array_of(*it, p + ".u_post", source);
        if (up.size() != u.size())
          fail(source + ": " + p + ".u_post: motor '" + n + "' has " + std::to_string(up.size()) + " values, its u " +
               std::to_string(u.size()) + "; give one per step");
        for (size_t k = 0; k < up.size(); ++k) post.push_back(finite_number(up[k], index_path(p + ".u_post", k), source));
      }
      seq.motors.push_back(n);
      seq.values.push_back(std::move(vals));
      seq.values_post.push_back(std::move(post));
    }
    return seq;
  } catch (const ParseFailure& f) {
    return Error::invalid(f.message);
  }
}

Result<ControlSequence> parse_controls_csv(const std::string& text, const std::string& source) {
  ControlSequence seq;
  bool have_header = false;
  long long expected_step = 0;
  int line_no = 0;
  int rows = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line = trim(std::string_view(text).substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') continue;

    std::vector<std::string_view> cells;
    size_t start = 0;
    while (true) {
      const size_t comma = line.find(',', start);
      std::string_view cell = trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start));
      if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') cell = cell.substr(1, cell.size() - 2);
      cells.push_back(cell);
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    const std::string where = source + ", line " + std::to_string(line_no);

    if (!have_header) {
      if (lower(cells[0]) != "step")
        return Error::invalid(where + ": the header must start with 'step', got '" + std::string(cells[0]) +
                              "'; expected e.g. step,left,right (one column per motor, named as in the robot file)");
      std::set<std::string> seen;
      for (size_t i = 1; i < cells.size(); ++i) {
        const std::string n(cells[i]);
        if (n.empty()) return Error::invalid(where + ": column " + std::to_string(i + 1) + " has no motor name");
        if (!seen.insert(n).second)
          return Error::invalid(where + ": motor '" + n + "' has two columns; keep one");
        seq.motors.push_back(n);
      }
      seq.values.resize(seq.motors.size());
      have_header = true;
      continue;
    }

    if (cells.size() != seq.motors.size() + 1)
      return Error::invalid(where + ": expected " + std::to_string(seq.motors.size() + 1) + " values (step and " +
                            std::to_string(seq.motors.size()) + " motors, as in the header), got " +
                            std::to_string(cells.size()));
    long long step = 0;
    if (!parse_int(cells[0], step))
      return Error::invalid(where + ": the step column must be an integer, got '" + std::string(cells[0]) + "'");
    if (rows == 0) {
      if (step != 0 && step != 1)
        return Error::invalid(where + ": the first row must be step 0 or 1, got " + std::to_string(step) +
                              "; list every step in order");
      expected_step = step;
    } else if (step != expected_step) {
      return Error::invalid(where + ": expected step " + std::to_string(expected_step) + ", got " +
                            std::to_string(step) + "; list every step once, in order");
    }
    ++expected_step;
    for (size_t m = 0; m < seq.motors.size(); ++m) {
      double v = 0;
      if (!parse_double(cells[m + 1], v))
        return Error::invalid(where + ": the value for motor '" + seq.motors[m] + "' is not a finite number: '" +
                              std::string(cells[m + 1]) + "'");
      seq.values[m].push_back(v);
    }
    ++rows;
  }
  if (!have_header) return Error::invalid(source + ": the file is empty; " + kControlsShape);
  if (rows == 0) return Error::invalid(source + ": has a header but no rows; add one row per step");
  return seq;
}

Result<ControlSequence> load_controls(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    return Error::io("controls file '" + path + "' does not exist (check the path)");
  Result<std::string> text = read_file(path);
  if (!text) return Error::io("cannot read the controls file: " + text.error().message);
  if (trim(*text).empty()) return Error::invalid(path + ": the controls file is empty; " + kControlsShape);
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".csv") return parse_controls_csv(*text, path);
  return parse_controls_json(*text, path);
}

Result<Eigen::MatrixXd> match_controls(const ControlSequence& controls, const std::vector<std::string>& motor_names,
                                       double time_step, int steps, const std::string& source) {
  if (steps < 0) return Error::invalid(std::string("the number of steps must not be negative, got ") + std::to_string(steps));
  if (controls.values.size() != controls.motors.size())
    return Error::invalid(source + ": internal mismatch between motor names and values");
  if (controls.dt) {
    const double dt = *controls.dt;
    if (std::abs(dt - time_step) > 1e-9 * std::max(dt, time_step))
      return Error::invalid(source + ": the controls were made for dt = " + number_text(dt) +
                            " s but the robot steps with simulation.time_step = " + number_text(time_step) +
                            " s; one value per step would play at the wrong speed. Regenerate the controls for this "
                            "robot, or set simulation.time_step to " + number_text(dt) + " in the robot file");
  }
  for (const std::string& n : controls.motors) {
    if (std::find(motor_names.begin(), motor_names.end(), n) == motor_names.end())
      return Error::invalid(source + ": motor '" + n + "' is not in the robot (its motors: " +
                            join_names(motor_names) + "); rename or remove it");
  }
  Eigen::MatrixXd u(steps, static_cast<Eigen::Index>(motor_names.size()));
  for (size_t m = 0; m < motor_names.size(); ++m) {
    auto it = std::find(controls.motors.begin(), controls.motors.end(), motor_names[m]);
    if (it == controls.motors.end())
      return Error::invalid(source + ": has no values for the robot's motor '" + motor_names[m] +
                            "' (the file has: " + join_names(controls.motors) + "); add them");
    const std::vector<double>& v = controls.values[static_cast<size_t>(it - controls.motors.begin())];
    if (v.empty()) return Error::invalid(source + ": motor '" + motor_names[m] + "' has no values");
    for (int k = 0; k < steps; ++k)
      u(k, static_cast<Eigen::Index>(m)) = v[std::min(static_cast<size_t>(k), v.size() - 1)];  // hold the last value
  }
  return u;
}

Result<Eigen::MatrixXd> match_controls(const ControlSequence& controls, const Model& model, int steps,
                                       const std::string& source) {
  std::vector<std::string> names;
  for (const MotorModel& m : model.motors) names.push_back(m.name);
  Result<Eigen::MatrixXd> u = match_controls(controls, names, model.time_step, steps, source);
  if (!u || controls.mode != ControlMode::kContraction) return u;
  // contractions outside the motor's bounds never reach the solver (1 um of slack for rounding)
  for (Eigen::Index m = 0; m < u->cols(); ++m) {
    const MotorModel& motor = model.motors[static_cast<size_t>(m)];
    for (Eigen::Index k = 0; k < u->rows(); ++k) {
      const double v = (*u)(k, m);
      if (v < motor.min_contraction - 1e-6 || v > motor.max_contraction + 1e-6) {
        return Error::invalid(source + ": motor '" + motor.name + "', step " + std::to_string(k + 1) +
                              ": contraction " + number_text(v) + " m is outside the motor's bounds [" +
                              number_text(motor.min_contraction) + ", " + number_text(motor.max_contraction) +
                              "] m; clamp the controls or widen motors[].min/max_contraction in the robot file");
      }
    }
  }
  return u;
}

ControlSequence make_control_sequence(const Model& model, const Eigen::MatrixXd& controls, ControlMode mode) {
  ControlSequence seq;
  seq.dt = model.time_step;
  seq.mode = mode;
  for (int m = 0; m < model.num_motors() && m < controls.cols(); ++m) {
    seq.motors.push_back(model.motors[m].name);
    std::vector<double> v(static_cast<size_t>(controls.rows()));
    for (Eigen::Index k = 0; k < controls.rows(); ++k) v[static_cast<size_t>(k)] = controls(k, m);
    seq.values.push_back(std::move(v));
  }
  return seq;
}

std::string controls_to_json(const ControlSequence& controls) {
  std::string out = "{\n  \"dt\": ";
  append_number(out, controls.dt.value_or(0.0));
  out += ",\n  \"mode\": \"";
  out += mode_name(controls.mode);
  out += "\",\n  \"motors\": [";
  for (size_t m = 0; m < controls.motors.size(); ++m) {
    out += m ? ",\n    " : "\n    ";
    out += "{\"name\": ";
    out += quoted(controls.motors[m]);
    out += ", \"u\": [";
    const auto& v = controls.values[m];
    for (size_t k = 0; k < v.size(); ++k) {
      if (k) out += ", ";
      append_number(out, v[k]);
    }
    out += "]}";
  }
  out += controls.motors.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

// ------------------------------------------------------------ trajectories

std::optional<StepStatus> step_status_from_string(const std::string& name) {
  for (StepStatus s : {StepStatus::kConverged, StepStatus::kIterationLimit, StepStatus::kLineSearchFailed,
                       StepStatus::kNonFinite, StepStatus::kNotPositiveDefinite}) {
    if (name == to_string(s)) return s;
  }
  return std::nullopt;
}

TrajectoryRecord make_trajectory_record(const Model& model, const Trajectory& trajectory, const std::string& robot_path,
                                        int requested_steps) {
  TrajectoryRecord r;
  r.robot = robot_path;
  r.robot_name = model.name;
  r.dt = model.time_step;
  r.nodes = model.num_nodes();
  r.complete = trajectory.ok();
  r.requested_steps = requested_steps >= 0 ? requested_steps : static_cast<int>(trajectory.controls.rows());
  r.states = trajectory.states;
  r.reports = trajectory.reports;
  r.com.reserve(r.states.size());
  for (const Eigen::VectorXd& x : r.states) r.com.push_back(center_of_mass(model, x));
  return r;
}

std::string trajectory_to_json(const TrajectoryRecord& r) {
  std::string out;
  out.reserve(r.states.size() * (static_cast<size_t>(r.nodes) * 3 * 22 + 8) + r.reports.size() * 100 + 1024);
  out += "{\n  \"format\": \"";
  out += kTrajectoryFormat;
  out += "\",\n  \"version\": ";
  out += std::to_string(kTrajectoryFileVersion);
  out += ",\n  \"robot\": ";
  out += quoted(r.robot);
  out += ",\n  \"robot_name\": ";
  out += quoted(r.robot_name);
  out += ",\n  \"dt\": ";
  append_number(out, r.dt);
  out += ",\n  \"steps\": ";
  out += std::to_string(r.steps());
  out += ",\n  \"requested_steps\": ";
  out += std::to_string(r.requested_steps);
  out += ",\n  \"nodes\": ";
  out += std::to_string(r.nodes);
  out += ",\n  \"complete\": ";
  out += r.complete ? "true" : "false";
  out += ",\n  \"com\": [";
  for (size_t k = 0; k < r.com.size(); ++k) {
    out += k ? ",\n    [" : "\n    [";
    for (int d = 0; d < 3; ++d) {
      if (d) out += ", ";
      append_number(out, r.com[k][d]);
    }
    out += "]";
  }
  out += r.com.empty() ? "]" : "\n  ]";
  out += ",\n  \"reports\": [";
  for (size_t k = 0; k < r.reports.size(); ++k) {
    const StepReport& s = r.reports[k];
    out += k ? ",\n    {\"status\": \"" : "\n    {\"status\": \"";
    out += to_string(s.status);
    out += "\", \"iterations\": ";
    out += std::to_string(s.iterations);
    out += ", \"residual\": ";
    append_number(out, s.residual);
    out += ", \"seconds\": ";
    append_number(out, s.seconds);
    out += "}";
  }
  out += r.reports.empty() ? "]" : "\n  ]";
  out += ",\n  \"states\": [";
  for (size_t k = 0; k < r.states.size(); ++k) {
    out += k ? ",\n    [" : "\n    [";
    const Eigen::VectorXd& x = r.states[k];
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      if (i) out += ',';
      append_number(out, x[i]);
    }
    out += "]";
  }
  out += r.states.empty() ? "]" : "\n  ]";
  out += "\n}\n";
  return out;
}

Result<TrajectoryRecord> parse_trajectory_json(const std::string& text, const std::string& source) {
  try {
    const Json root = parse_json_text(text, source, "a trajectory file is written by 'sinew --headless simulate'");
    if (!root.is_object()) fail(source + ": expected a JSON object, got " + root.type_name());
    const Json& format = member(root, "format", "", source);
    if (!format.is_string() || format.get<std::string>() != kTrajectoryFormat)
      fail(source + ": format is " + format.dump() + ", expected \"" + kTrajectoryFormat +
           "\" (is this a trajectory written by 'sinew --headless simulate'?)");
    const int version = integer(member(root, "version", "", source), "version", source);
    if (version != kTrajectoryFileVersion)
      fail(source + ": version " + std::to_string(version) + " is not supported (this build reads version " +
           std::to_string(kTrajectoryFileVersion) + "); re-run the simulation with this build");

    TrajectoryRecord r;
    const Json& robot = member(root, "robot", "", source);
    const Json& robot_name = member(root, "robot_name", "", source);
    if (!robot.is_string()) fail(source + ": robot: expected a string, got " + robot.type_name());
    if (!robot_name.is_string()) fail(source + ": robot_name: expected a string, got " + robot_name.type_name());
    r.robot = robot.get<std::string>();
    r.robot_name = robot_name.get<std::string>();
    r.dt = finite_number(member(root, "dt", "", source), "dt", source);
    const int steps = integer(member(root, "steps", "", source), "steps", source);
    r.requested_steps = root.contains("requested_steps")
                            ? integer(root["requested_steps"], "requested_steps", source)
                            : steps;
    r.nodes = integer(member(root, "nodes", "", source), "nodes", source);
    const Json& complete = member(root, "complete", "", source);
    if (!complete.is_boolean()) fail(source + ": complete: expected true or false, got " + complete.dump());
    r.complete = complete.get<bool>();

    const Json& states = array_of(member(root, "states", "", source), "states", source);
    const Json& com = array_of(member(root, "com", "", source), "com", source);
    const Json& reports = array_of(member(root, "reports", "", source), "reports", source);
    const auto count_error = [&](const char* what, size_t got, size_t expected) {
      fail(source + ": " + what + " has " + std::to_string(got) + " entries but steps = " + std::to_string(steps) +
           " needs " + std::to_string(expected) + "; the file is damaged, re-run the simulation");
    };
    if (states.size() != static_cast<size_t>(steps) + 1) count_error("states", states.size(), steps + 1);
    if (com.size() != static_cast<size_t>(steps) + 1) count_error("com", com.size(), steps + 1);
    if (reports.size() != static_cast<size_t>(steps)) count_error("reports", reports.size(), steps);

    r.states.reserve(states.size());
    for (size_t k = 0; k < states.size(); ++k) {
      const std::string p = index_path("states", k);
      const Json& s = array_of(states[k], p, source);
      if (s.size() != 3 * static_cast<size_t>(r.nodes))
        fail(source + ": " + p + " has " + std::to_string(s.size()) + " numbers, expected 3 * nodes = " +
             std::to_string(3 * r.nodes));
      Eigen::VectorXd x(static_cast<Eigen::Index>(s.size()));
      for (size_t i = 0; i < s.size(); ++i) x[static_cast<Eigen::Index>(i)] = number_or_null(s[i], index_path(p, i), source);
      r.states.push_back(std::move(x));
    }
    r.com.reserve(com.size());
    for (size_t k = 0; k < com.size(); ++k) {
      const std::string p = index_path("com", k);
      const Json& c = array_of(com[k], p, source);
      if (c.size() != 3) fail(source + ": " + p + ": expected [x, y, z], got " + std::to_string(c.size()) + " numbers");
      r.com.emplace_back(number_or_null(c[0], p, source), number_or_null(c[1], p, source),
                         number_or_null(c[2], p, source));
    }
    r.reports.reserve(reports.size());
    for (size_t k = 0; k < reports.size(); ++k) {
      const std::string p = index_path("reports", k);
      const Json& j = reports[k];
      if (!j.is_object()) fail(source + ": " + p + ": expected an object, got " + j.type_name());
      StepReport s;
      const Json& status = member(j, "status", p, source);
      const auto st = status.is_string() ? step_status_from_string(status.get<std::string>()) : std::nullopt;
      if (!st) fail(source + ": " + p + ".status: unknown step status " + status.dump());
      s.status = *st;
      s.iterations = integer(member(j, "iterations", p, source), p + ".iterations", source);
      s.residual = number_or_null(member(j, "residual", p, source), p + ".residual", source);
      s.seconds = number_or_null(member(j, "seconds", p, source), p + ".seconds", source);
      r.reports.push_back(s);
    }
    return r;
  } catch (const ParseFailure& f) {
    return Error::invalid(f.message);
  } catch (const Json::exception& e) {
    return Error::invalid(source + ": unexpected content (" + e.what() + ")");
  }
}

Status save_trajectory(const std::string& path, const TrajectoryRecord& record) {
  return write_file_atomic(path, trajectory_to_json(record));
}

Result<TrajectoryRecord> load_trajectory(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error::io("trajectory file '" + path + "' does not exist");
  Result<std::string> text = read_file(path);
  if (!text) return Error::io("cannot read the trajectory file: " + text.error().message);
  return parse_trajectory_json(*text, path);
}

// ------------------------------------------------------------ ParaView

std::string vtu_frame_name(int frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%04d.vtu", frame);
  return buf;
}

Status write_vtu_animation(const std::string& dir, const TetMesh& rest, const std::vector<Eigen::VectorXd>& states,
                           double dt) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return Error::io("VTU folder '" + dir + "' does not exist; create it or choose another folder");
  const Eigen::Index n = rest.nodes.rows();
  std::string pvd =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  TetMesh frame;
  frame.tets = rest.tets;
  for (size_t k = 0; k < states.size(); ++k) {
    const Eigen::VectorXd& x = states[k];
    if (x.size() != 3 * n)
      return Error::invalid(std::string("VTU frame ") + std::to_string(k) + ": the state has " + std::to_string(x.size()) +
                            " values but the mesh has " + std::to_string(n) + " nodes (3 values each)");
    frame.nodes = Eigen::Map<const RowMatrixX3d>(x.data(), n, 3);
    VtuField displacement{"displacement", frame.nodes - rest.nodes};
    const std::string name = vtu_frame_name(static_cast<int>(k));
    if (Status s = write_vtu((fs::path(dir) / name).string(), frame, {displacement}); !s) return s.error();
    pvd += "    <DataSet timestep=\"";
    append_number(pvd, static_cast<double>(k) * dt);
    pvd += "\" group=\"\" part=\"0\" file=\"" + name + "\"/>\n";
  }
  pvd += "  </Collection>\n</VTKFile>\n";
  return write_file_atomic((fs::path(dir) / "motion.pvd").string(), pvd);
}

}  // namespace sinew
