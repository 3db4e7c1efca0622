#pragma once
// Simulated trajectories: JSON ("format": "sinew-trajectory", "version"), written atomically
// by 'sinew --headless simulate' and the sweeps, read strictly through the JSON archive
// (common/json_archive.hpp). Every error message names the file and the place in it.
// This header also brings in the controls (io/controls_io.hpp) and ParaView
// (io/vtu_io.hpp) formats, which lived here before; new code includes those directly.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/field.hpp"
#include "common/result.hpp"
#include "io/controls_io.hpp"
#include "io/vtu_io.hpp"
#include "model/model.hpp"
#include "sim/rollout.hpp"
#include "sim/simulator.hpp"

namespace sinew {

inline constexpr int kTrajectoryFileVersion = 1;

// the content of a trajectory file
struct TrajectoryRecord {
  std::string robot;        // path of the robot file, as given
  std::string robot_name;
  double dt = 0;            // [s]
  int nodes = 0;
  bool complete = false;    // false if the rollout stopped early (a step failed or was cancelled)
  int requested_steps = 0;  // steps asked for; steps() may be fewer when incomplete
  std::vector<Eigen::Vector3d> com;        // centre of mass per state [m]
  std::vector<StepReport> reports;         // one per step (status, iterations, residual, seconds)
  std::vector<Eigen::VectorXd> states;     // 3N per state, node-major; states[0] is the initial state
  int steps() const { return static_cast<int>(reports.size()); }
};

// ---------------------------------------------------------------- the file's fields

// a step's status as the file stores it: to_string's words, so the file says what the
// command line prints (and a cancelled run's last step reads back)
inline std::span<const EnumWord<StepStatus>> enum_words(StepStatus) {
  static const EnumWord<StepStatus> w[] = {
      {StepStatus::kConverged, to_string(StepStatus::kConverged)},
      {StepStatus::kIterationLimit, to_string(StepStatus::kIterationLimit)},
      {StepStatus::kLineSearchFailed, to_string(StepStatus::kLineSearchFailed)},
      {StepStatus::kNonFinite, to_string(StepStatus::kNonFinite)},
      {StepStatus::kNotPositiveDefinite, to_string(StepStatus::kNotPositiveDefinite)},
      {StepStatus::kCancelled, to_string(StepStatus::kCancelled)},
  };
  return w;
}

// what a trajectory file keeps of a step's report: enough to see where and how a run
// struggled; the solver's internals (factorizations, halvings, energy) stay in memory
template <class V, FieldsOf<StepReport> T>
void visit_fields(V& v, T& r) {
  v(Field("status").named("Status").required(), r.status);
  v(Field("iterations").named("Newton iterations").required().ge(0), r.iterations);
  // a failed step's residual can be infinite, and a cancelled one's NaN
  v(Field("residual").named("Residual").about("max node residual force / robot weight").required().ge(0).nonfinite_as_null(), r.residual);
  v(Field("seconds").named("Wall time").in("s").required().ge(0).nonfinite_as_null(), r.seconds);
}

// the file's top level, after "format" and "version", and "steps" (the number of reports,
// which the reader checks the arrays against), all three handled in trajectory_io.cpp
template <class V, FieldsOf<TrajectoryRecord> T>
void visit_fields(V& v, T& r) {
  v(Field("robot").named("Robot file").about("the robot file's path, as given to the simulation").required(), r.robot);
  v(Field("robot_name").named("Robot").required(), r.robot_name);
  v(Field("dt").named("Time step").in("s").required().gt(0), r.dt);
  v(Field("requested_steps").named("Requested steps").about("steps asked for; absent in a file that ran them all").ge(0), r.requested_steps);
  v(Field("nodes").named("Nodes").required().ge(0), r.nodes);
  v(Field("complete").named("Complete").about("false when the rollout stopped early (a step failed or was cancelled)").required(), r.complete);
  // a diverged state holds NaN and infinities, which the file keeps (as null) to show where
  v(Field("com").named("Centre of mass").in("m").about("per state").required().shaped("[x, y, z] in metres").nonfinite_as_null(), r.com);
  v(Field("reports").named("Step reports").required(), r.reports);
  v(Field("states").named("States").in("m").about("3 numbers per node, node-major, per state; states[0] is the initial state")
        .required().nonfinite_as_null(), r.states);
}

// ---------------------------------------------------------------- reading and writing

TrajectoryRecord make_trajectory_record(const Model& model, const Trajectory& trajectory, const std::string& robot_path,
                                        int requested_steps = -1);
std::string trajectory_to_json(const TrajectoryRecord& record);
Result<TrajectoryRecord> parse_trajectory_json(const std::string& text, const std::string& source = "trajectory");
Status save_trajectory(const std::string& path, const TrajectoryRecord& record);  // atomic
Result<TrajectoryRecord> load_trajectory(const std::string& path);

// parses to_string(StepStatus) back
std::optional<StepStatus> step_status_from_string(const std::string& name);

}  // namespace sinew
