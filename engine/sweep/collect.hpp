#pragma once
// The table of a sweep: one row per task with its parameter values, its state and
// the headline figures of its result under the result file's own names (and the
// task's own wall time, "seconds"), for DIR/table.csv, the plots and the editor.
#include <optional>
#include <string>
#include <vector>

#include "sweep/sweep_folder.hpp"

namespace sinew {

struct SweepRow {
  int index = 0;
  std::vector<Json> values;                  // per parameter
  TaskState state = TaskState::kMissing;
  std::string reason;                        // failed / interrupted
  std::vector<std::optional<double>> figures;  // per SweepTable::figure_names; empty where the result has none
  std::string robot_file, result_file;       // the task's (result_file empty until done)
};

struct SweepTable {
  std::vector<std::string> parameter_paths;
  std::vector<std::string> figure_names;
  std::vector<SweepRow> rows;
  int count(TaskState state) const;
};

// the figures, as named in a result file: "speed_body_lengths_per_min", "objective",
// "heading_change_deg", then from its "report" "speed_cycles_3_4_body_lengths_per_min" and
// "max_tilt_deg", and "seconds", the task's own wall time from its status
const std::vector<std::string>& sweep_figure_names();

SweepTable collect_sweep(const SweepFolder& folder);

// the table's columns: index, the parameters, status, the figures, reason
int sweep_column_count(const SweepTable& table);
std::string sweep_column_name(const SweepTable& table, int column);
std::string sweep_cell_text(const SweepTable& table, const SweepRow& row, int column);
// the rows in the order of one column (numbers as numbers; empty cells last either way), ties by index
std::vector<int> sorted_sweep_rows(const SweepTable& table, int column, bool descending);

// index,<parameter paths>,status,<figures>,reason (RFC 4180 quoting where needed)
std::string sweep_table_csv(const SweepTable& table);

}  // namespace sinew
