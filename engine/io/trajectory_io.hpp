#pragma once
// File formats shared by the command line and the editor:
//  - control sequences (what drives the motors): JSON
//      {"dt": s, "mode": "contraction"|"tension" (optional), "motors": [{"name": .., "u": [..]}, ..]}
//    (a motor of an optimization result also has "u_post": [..], the zero-slack controls)
//    also found under the key "controls" of a larger object (an optimization result), or CSV
//      step,<motor name>,<motor name>,...
//      1,0.0,0.001
//  - simulated trajectories (JSON, "format": "sinew-trajectory"), written atomically;
//  - ParaView animations: one VTU file per state plus a PVD collection.
// Every error message names the file, the place in it, and what to try.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "mesh/mesh.hpp"
#include "model/model.hpp"
#include "sim/rollout.hpp"
#include "sim/step_problem.hpp"

namespace sinew {

// ---------------------------------------------------------------- controls

struct ControlSequence {
  std::optional<double> dt;                   // [s] the steps were made for; CSV files carry none
  ControlMode mode = ControlMode::kContraction;
  std::vector<std::string> motors;            // motor names, in file order
  std::vector<std::vector<double>> values;    // values[m][k-1]: motor m at step k
  // an optimization result's zero-slack controls "u_post", like values; empty where the file has none
  std::vector<std::vector<double>> values_post;
  int length() const;                         // the longest sequence (steps the file describes)
};

// `source` names the text in error messages (usually the file path)
Result<ControlSequence> parse_controls_json(const std::string& text, const std::string& source = "controls");
Result<ControlSequence> parse_controls_csv(const std::string& text, const std::string& source = "controls");
// reads a file; ".csv" files are CSV, everything else JSON
Result<ControlSequence> load_controls(const std::string& path);

// the K by #motors control matrix (row k-1 drives step k) for a robot whose motors
// are named `motor_names` and which steps with `time_step`: motors are matched by
// name, every robot motor needs values and every file motor must exist, the file's dt
// must equal the time step, and sequences shorter than `steps` hold their last value
Result<Eigen::MatrixXd> match_controls(const ControlSequence& controls, const std::vector<std::string>& motor_names,
                                       double time_step, int steps, const std::string& source = "controls");
Result<Eigen::MatrixXd> match_controls(const ControlSequence& controls, const Model& model, int steps,
                                       const std::string& source = "controls");

// the inverse: a sequence from a control matrix, for writing with controls_to_json
ControlSequence make_control_sequence(const Model& model, const Eigen::MatrixXd& controls,
                                      ControlMode mode = ControlMode::kContraction);
std::string controls_to_json(const ControlSequence& controls);

// ---------------------------------------------------------------- trajectories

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

TrajectoryRecord make_trajectory_record(const Model& model, const Trajectory& trajectory, const std::string& robot_path,
                                        int requested_steps = -1);
std::string trajectory_to_json(const TrajectoryRecord& record);
Result<TrajectoryRecord> parse_trajectory_json(const std::string& text, const std::string& source = "trajectory");
Status save_trajectory(const std::string& path, const TrajectoryRecord& record);  // atomic
Result<TrajectoryRecord> load_trajectory(const std::string& path);

// parses to_string(StepStatus) back
std::optional<StepStatus> step_status_from_string(const std::string& name);

// ---------------------------------------------------------------- ParaView

// dir/frame_0000.vtu ... (the tets at each state, with a "displacement" point field
// relative to `rest`) and dir/motion.pvd, a collection with one timestep per state
// (t = k dt). The folder must exist. Files are written atomically.
Status write_vtu_animation(const std::string& dir, const TetMesh& rest, const std::vector<Eigen::VectorXd>& states,
                           double dt);
std::string vtu_frame_name(int frame);  // "frame_0000.vtu"

}  // namespace sinew
