// Control sequences: the JSON file through the archive and the field lists of
// io/controls_io.hpp, the CSV file by line, and matching either to a robot's motors.
#include "io/controls_io.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>
#include <string_view>

#include "common/atomic_file.hpp"
#include "common/json_archive.hpp"
#include "io/json_text.hpp"

namespace sinew {

namespace {

constexpr const char* kControlsShape =
    "a controls file is JSON {\"dt\": seconds, \"motors\": [{\"name\": ..., \"u\": [one value per step]}]} "
    "or CSV with the header step,<motor names...>";

// shortest text that reads back to the same double
std::string number_text(double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ptr);
}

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

// the controls object at `path` ("" or "controls"): its fields, then what relates them
ControlsFile read_controls_object(const Json& c, const std::string& path) {
  json_object(c, path);
  // the one field people leave out of hand-made files: say what it is
  if (!c.contains("dt"))
    archive_fail(json_key_path(path, "dt"), "missing (the time step the controls were made for, e.g. \"dt\": 0.033)");
  ControlsFile file;
  read_fields_or_throw(c, path, file);
  std::set<std::string> seen;
  for (size_t i = 0; i < file.motors.size(); ++i) {
    const MotorControls& m = file.motors[i];
    const std::string p = json_index_path(json_key_path(path, "motors"), i);
    if (!seen.insert(m.name).second)
      archive_fail(json_key_path(p, "name"), "motor '" + m.name + "' is listed twice; keep one entry");
    if (m.u.empty())
      archive_fail(json_key_path(p, "u"), "motor '" + m.name + "' has no values; give at least one (one per step)");
    if (m.u_post && m.u_post->size() != m.u.size())
      archive_fail(json_key_path(p, "u_post"), "motor '" + m.name + "' has " + std::to_string(m.u_post->size()) +
                                                   " values, its u " + std::to_string(m.u.size()) + "; give one per step");
  }
  return file;
}

}  // namespace

int ControlSequence::length() const {
  size_t n = 0;
  for (const auto& v : values) n = std::max(n, v.size());
  return static_cast<int>(n);
}

ControlSequence control_sequence_of(const ControlsFile& file) {
  ControlSequence seq;
  seq.dt = file.dt;
  seq.mode = file.mode;
  for (const MotorControls& m : file.motors) {
    seq.motors.push_back(m.name);
    seq.values.push_back(m.u);
    seq.values_post.push_back(m.u_post.value_or(std::vector<double>{}));
  }
  return seq;
}

ControlsFile controls_file_of(const ControlSequence& controls) {
  ControlsFile file;
  file.dt = controls.dt.value_or(0.0);
  file.mode = controls.mode;
  for (size_t m = 0; m < controls.motors.size(); ++m) {
    MotorControls mc;
    mc.name = controls.motors[m];
    if (m < controls.values.size()) mc.u = controls.values[m];
    if (m < controls.values_post.size() && !controls.values_post[m].empty()) mc.u_post = controls.values_post[m];
    file.motors.push_back(std::move(mc));
  }
  return file;
}

Result<ControlSequence> parse_controls_json(const std::string& text, const std::string& source) {
  Result<Json> root = parse_file_json(text, source, kControlsShape);
  if (!root) return root.error();
  try {
    if (!root->is_object())
      return Error::invalid(source + ": expected a JSON object, got " + root->type_name() + "; " + kControlsShape);
    // an optimization result wraps its controls: its other keys are the result's, read by its reader
    if (auto it = root->find("controls"); it != root->end()) return control_sequence_of(read_controls_object(*it, "controls"));
    if (!root->contains("motors"))
      return Error::invalid(source + ": has neither a 'motors' array nor a 'controls' object; " + kControlsShape);
    return control_sequence_of(read_controls_object(*root, ""));
  } catch (const ArchiveFailure& f) {
    return Error::invalid(source + ": " + f.message);
  } catch (const Json::exception& e) {  // should not happen: the archive checks every access first
    return Error{ErrorCode::kInternal, source + ": reading the controls: " + e.what()};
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
  return json_with_records_on_lines(write_fields(controls_file_of(controls)));
}

}  // namespace sinew
