#include "sweep/collect.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/atomic_file.hpp"

namespace sinew {

namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number_cell(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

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

int SweepTable::count(TaskState state) const {
  int n = 0;
  for (const auto& r : rows) n += r.state == state;
  return n;
}

SweepTable collect_sweep(const SweepFolder& folder) {
  SweepTable t;
  t.parameter_paths = folder.parameter_paths;
  t.figure_names = sweep_figure_names();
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
        else if (auto v = figure(j, name.c_str())) row.figures[f] = v;
        else row.figures[f] = figure(report, name.c_str());
      }
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string sweep_table_csv(const SweepTable& t) {
  std::string s = "index";
  for (const auto& p : t.parameter_paths) s += "," + csv_cell(p);
  s += ",status";
  for (const auto& f : t.figure_names) s += "," + csv_cell(f);
  s += ",reason\n";
  for (const SweepRow& r : t.rows) {
    s += std::to_string(r.index);
    for (const auto& v : r.values) s += "," + csv_cell(sweep_value_text(v));
    s += ",";
    s += to_string(r.state);
    for (const auto& f : r.figures) s += "," + (f ? number_cell(*f) : std::string());
    s += "," + csv_cell(r.reason) + "\n";
  }
  return s;
}

}  // namespace sinew
