#include "sweep/collect.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "calib/calibrate.hpp"
#include "common/atomic_file.hpp"
#include "common/field.hpp"

namespace sinew {

namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number_cell(double v) { return format_number(v); }

// a number under `key` of `j`, if there is one
std::optional<double> figure(const SweepJson& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

const std::vector<std::string>& sweep_figure_names() {
  static const std::vector<std::string> names = {"speed_body_lengths_per_min", "objective", "heading_change_deg",
                                                 "speed_cycles_3_4_body_lengths_per_min", "max_tilt_deg", "seconds"};
  return names;
}

namespace {
// the figures of a calibration task: marker errors, then each fitted parameter and its standard error
std::vector<std::string> calibration_figure_names(const SweepTaskSpec& task) {
  std::vector<std::string> names = {"rms_error_before_m", "rms_error_after_m"};
  if (auto fit = parse_parameter_list(task.fit))
    for (ModelParameter p : *fit) {
      names.push_back(parameter_name(p));
      names.push_back(std::string(parameter_name(p)) + "_std_error");
    }
  names.push_back("seconds");
  return names;
}

std::optional<double> calibration_figure(const SweepJson& j, const std::string& name) {
  if (auto v = figure(j, name.c_str())) return v;
  if (!j.is_object() || !j.contains("parameters") || !j["parameters"].is_object()) return std::nullopt;
  const SweepJson& params = j["parameters"];
  const std::string suffix = "_std_error";
  if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
    const std::string p = name.substr(0, name.size() - suffix.size());
    return params.contains(p) ? figure(params[p], "std_error") : std::nullopt;
  }
  return params.contains(name) ? figure(params[name], "value") : std::nullopt;
}
}  // namespace

int SweepTable::count(TaskState state) const {
  int n = 0;
  for (const auto& r : rows) n += r.state == state;
  return n;
}

SweepTable collect_sweep(const SweepFolder& folder) {
  SweepTable t;
  t.parameter_paths = folder.parameter_paths;
  const bool calibration = folder.spec.task.kind == SweepTaskKind::kCalibrate;
  t.figure_names = calibration ? calibration_figure_names(folder.spec.task) : sweep_figure_names();
  for (int i = 0; i < folder.size(); ++i) {
    SweepRow row;
    row.index = i;
    row.values = folder.points[static_cast<size_t>(i)].values;
    row.robot_file = folder.robot_file(i);
    const TaskStatus s = read_task_status(folder, i);
    row.state = s.state;
    row.reason = s.reason;
    if (running_task_is_dead(s)) {
      row.state = TaskState::kInterrupted;
      row.reason = "its process (pid " + std::to_string(s.pid) + ") is gone: killed or the machine went down";
    }
    row.figures.assign(t.figure_names.size(), std::nullopt);
    if (row.state == TaskState::kDone) {
      row.result_file = folder.result_file(i);
      SweepJson j;
      if (auto text = read_file(row.result_file)) {
        try {
          j = SweepJson::parse(*text);
        } catch (const std::exception&) {
        }
      }
      const SweepJson report = j.is_object() && j.contains("report") ? j["report"] : SweepJson();
      for (size_t f = 0; f < t.figure_names.size(); ++f) {
        const std::string& name = t.figure_names[f];
        if (name == "seconds") row.figures[f] = s.seconds;
        else if (calibration) row.figures[f] = calibration_figure(j, name);
        else if (auto v = figure(j, name.c_str())) row.figures[f] = v;
        else row.figures[f] = figure(report, name.c_str());
      }
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

int sweep_column_count(const SweepTable& t) {
  return 3 + static_cast<int>(t.parameter_paths.size() + t.figure_names.size());
}

std::string sweep_column_name(const SweepTable& t, int c) {
  const int np = static_cast<int>(t.parameter_paths.size()), nf = static_cast<int>(t.figure_names.size());
  if (c == 0) return "index";
  if (c <= np) return t.parameter_paths[static_cast<size_t>(c - 1)];
  if (c == np + 1) return "status";
  if (c <= np + 1 + nf) return t.figure_names[static_cast<size_t>(c - np - 2)];
  return "reason";
}

namespace {

// a cell as a number where it is one
std::optional<double> cell_number(const SweepTable& t, const SweepRow& r, int c) {
  const int np = static_cast<int>(t.parameter_paths.size()), nf = static_cast<int>(t.figure_names.size());
  if (c == 0) return r.index;
  if (c <= np) {
    const SweepJson& v = r.values[static_cast<size_t>(c - 1)];
    if (v.is_number()) return v.get<double>();
    return std::nullopt;
  }
  if (c > np + 1 && c <= np + 1 + nf) return r.figures[static_cast<size_t>(c - np - 2)];
  return std::nullopt;
}

}  // namespace

std::string sweep_cell_text(const SweepTable& t, const SweepRow& r, int c) {
  const int np = static_cast<int>(t.parameter_paths.size()), nf = static_cast<int>(t.figure_names.size());
  if (c == 0) return std::to_string(r.index);
  if (c <= np) return sweep_value_text(r.values[static_cast<size_t>(c - 1)]);
  if (c == np + 1) return to_string(r.state);
  if (c <= np + 1 + nf) {
    const auto& f = r.figures[static_cast<size_t>(c - np - 2)];
    return f ? number_cell(*f) : std::string();
  }
  return r.reason;
}

std::vector<int> sorted_sweep_rows(const SweepTable& t, int column, bool descending) {
  std::vector<int> order(t.rows.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  const auto key = [&](int i) { return cell_number(t, t.rows[static_cast<size_t>(i)], column); };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const auto ka = key(a), kb = key(b);
    const bool numeric = ka || kb || column == 0;
    if (numeric) {
      if (!ka || !kb) return ka.has_value() && !kb.has_value();  // empty cells last
      if (*ka != *kb) return descending ? *ka > *kb : *ka < *kb;
      return false;
    }
    const std::string sa = sweep_cell_text(t, t.rows[static_cast<size_t>(a)], column);
    const std::string sb = sweep_cell_text(t, t.rows[static_cast<size_t>(b)], column);
    if (sa.empty() != sb.empty()) return !sa.empty();
    if (sa != sb) return descending ? sa > sb : sa < sb;
    return false;
  });
  return order;
}

std::string sweep_table_csv(const SweepTable& t) {
  // cell by cell with += (GCC 12 warns falsely about "," + std::string, -Wrestrict)
  std::string s = "index";
  const auto cell = [&s](const std::string& text) {
    s += ',';
    s += csv_cell(text);
  };
  for (const auto& p : t.parameter_paths) cell(p);
  cell("status");
  for (const auto& f : t.figure_names) cell(f);
  cell("reason");
  s += '\n';
  for (const SweepRow& r : t.rows) {
    s += std::to_string(r.index);
    for (const auto& v : r.values) cell(sweep_value_text(v));
    cell(to_string(r.state));
    for (const auto& f : r.figures) cell(f ? number_cell(*f) : std::string());
    cell(r.reason);
    s += '\n';
  }
  return s;
}

}  // namespace sinew
