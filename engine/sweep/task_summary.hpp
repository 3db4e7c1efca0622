#pragma once
// A simulate task's result.json ("format": "sinew-sweep-simulation"): its trajectory is
// DIR/tasks/NNNN/trajectory.json (io/trajectory_io.hpp); this summary holds the figures the
// sweep's table reads, under the names optimize's result files use.
#include <string>

#include <Eigen/Core>

#include "common/json_archive.hpp"
#include "common/result.hpp"

namespace sinew {

inline constexpr int kSimulationSummaryVersion = 1;

// the robot the task simulated, as a result file names it
struct TaskRobot {
  std::string path, name;
  std::string hash;  // FNV-1a 64 of the robot file's bytes, hex (io/result_io.hpp: fnv1a_hex)
  double body_length = 0;
  bool operator==(const TaskRobot&) const = default;
};

struct SimulationTiming {
  double total = 0;  // the task's own wall time [s]
  bool operator==(const SimulationTiming&) const = default;
};

struct SimulationSummary {
  TaskRobot robot;
  std::string trajectory = "trajectory.json";  // beside this file
  int steps = 0;
  bool complete = false;  // every step converged
  Eigen::Vector3d com_start = Eigen::Vector3d::Zero(), com_end = Eigen::Vector3d::Zero();
  double speed_body_lengths_per_min = 0;
  SimulationTiming timing;
  bool operator==(const SimulationSummary&) const = default;
};

template <class V, FieldsOf<TaskRobot> T>
void visit_fields(V& v, T& r) {
  v(Field("path"), r.path);
  v(Field("name"), r.name);
  v(Field("hash_fnv1a64"), r.hash);
  v(Field("body_length").in("m").ge(0), r.body_length);
}
template <class V, FieldsOf<SimulationTiming> T>
void visit_fields(V& v, T& t) {
  v(Field("total").in("s").ge(0), t.total);
}
template <class V, FieldsOf<SimulationSummary> T>
void visit_fields(V& v, T& s) {
  v(Field("robot"), s.robot);
  v(Field("trajectory").about("the trajectory file, relative to this one").nonempty(), s.trajectory);
  v(Field("steps").ge(0), s.steps);
  v(Field("complete").about("false: a step did not converge and the trajectory stops there"), s.complete);
  v(Field("com_start").in("m").shaped("[x, y, z] in metres"), s.com_start);
  v(Field("com_end").in("m").shaped("[x, y, z] in metres"), s.com_end);
  v(Field("speed_body_lengths_per_min").in("BL/min"), s.speed_body_lengths_per_min);
  v(Field("timing"), s.timing);
}

// format and version, then the fields
std::string simulation_summary_to_json(const SimulationSummary& s);
Status save_simulation_summary(const std::string& path, const SimulationSummary& s);  // atomic
// strict: the file names its format, and every key is known and of its type
Result<SimulationSummary> parse_simulation_summary(const std::string& text, const std::string& source);
Result<SimulationSummary> load_simulation_summary(const std::string& path);

}  // namespace sinew
