#include "sweep/collect.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "calib/calibration_file.hpp"
#include "common/field.hpp"
#include "io/result_io.hpp"
#include "model/parameters.hpp"
#include "sweep/task_summary.hpp"

namespace sinew {

namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number_cell(double v) { return format_number(v); }

}  // namespace

const std::vector<std::string>& sweep_figure_names() {
  static const std::vector<std::string> names = {"speed_body_lengths_per_min", "objective", "heading_change_deg",
                                                 "speed_cycles_3_4_body_lengths_per_min", "max_tilt_deg", "seconds"};
  return names;
}

namespace {

// a figure of an optimize task's result file (io/result_io.hpp), by its name there
std::optional<double> optimize_figure(const ResultRecord& r, const std::string& name) {
  if (name == "speed_body_lengths_per_min") return r.speed_body_lengths_per_min;
  if (name == "objective") return r.objective;
  if (name == "heading_change_deg") return r.heading_change_deg;
  if (name == "speed_cycles_3_4_body_lengths_per_min") return r.speed_cycles_3_4;
  if (name == "max_tilt_deg") return r.max_tilt_deg;
  return std::nullopt;
}

// a simulate task has only its speed among the figures
std::optional<double> simulate_figure(const SimulationSummary& s, const std::string& name) {
  if (name == "speed_body_lengths_per_min") return s.speed_body_lengths_per_min;
  return std::nullopt;
}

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

std::optional<double> calibration_figure(const CalibrationFile& f, const std::string& name) {
  if (name == "rms_error_before_m") return f.rms_error_before_m;
  if (name == "rms_error_after_m") return f.rms_error_after_m;
  const std::string suffix = "_std_error";
  if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
    const CalibratedParameter* p = f.parameters.find(name.substr(0, name.size() - suffix.size()));
    return p ? p->std_error.value : std::nullopt;
  }
  const CalibratedParameter* p = f.parameters.find(name);
  return p ? std::optional<double>(p->value) : std::nullopt;
}

// the figures of a done task from its result file, read by the reader of the file its kind
// writes; a file that cannot be read leaves them empty
void read_figures(const SweepTaskSpec& task, const std::string& result_file, const std::vector<std::string>& names,
                  std::vector<std::optional<double>>& figures) {
  const auto fill = [&](const auto& record, auto figure) {
    for (size_t f = 0; f < names.size(); ++f)
      if (names[f] != "seconds") figures[f] = figure(record, names[f]);
  };
  switch (task.kind) {
    case SweepTaskKind::kOptimize:
      if (auto r = load_result(result_file)) fill(*r, optimize_figure);
      break;
    case SweepTaskKind::kSimulate:
      if (auto s = load_simulation_summary(result_file)) fill(*s, simulate_figure);
      break;
    case SweepTaskKind::kCalibrate:
      if (auto c = load_calibration_result(result_file)) fill(*c, calibration_figure);
      break;
  }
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
      read_figures(folder.spec.task, row.result_file, t.figure_names, row.figures);
      for (size_t f = 0; f < t.figure_names.size(); ++f)
        if (t.figure_names[f] == "seconds") row.figures[f] = s.seconds;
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
    const Json& v = r.values[static_cast<size_t>(c - 1)];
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
