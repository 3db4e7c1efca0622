#pragma once
// Optimization result files: self-describing JSON ("format": "sinew-result")
// with the robot (path and content hash), the gait settings, per-iteration
// reports, timing, the COM trajectory and its target, speed and heading, and the
// controls (u and zero-slack u_post per motor) in the control-file format, so a
// result can be simulated, plotted, warm-started from or played on motors.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "opt/optimizer.hpp"

namespace sinew {

inline constexpr int kResultFileVersion = 1;

struct ResultRecord {
  std::string robot_path, robot_name, robot_hash;  // hash: FNV-1a 64 of the robot file's bytes, hex
  std::string gait_name;
  std::optional<GaitSettings> gait;  // the settings used; absent in a file written without them
  double dt = 0;
  ControlMode mode = ControlMode::kContraction;
  std::vector<std::string> motor_names;
  Eigen::MatrixXd controls, controls_post;  // K by #motors
  Eigen::VectorXd z;                        // keyframe parameters
  Eigen::MatrixXd keyframes;                // #motors by keyframes per cycle
  bool symmetric = false;
  std::vector<IterationReport> iterations;
  std::string stop_reason;
  double rollout_seconds = 0, sensitivity_seconds = 0, iteration_seconds = 0, total_seconds = 0;
  std::vector<Eigen::Vector3d> com, target;  // per state (com: K+1 from x_0) and per step (target: K)
  double speed_body_lengths_per_min = 0, heading_change_deg = 0, body_length = 0;
  double objective = 0;
  std::map<std::string, double> objective_terms;  // the objective per term ("com", "slack", ...)
  // the best controls with the cycle played four times: speeds of cycles 1-2 and 3-4 [BL/min]
  double speed_cycles_1_2 = 0, speed_cycles_3_4 = 0;
  double target_heading_change_deg = 0;  // of the target path over the cycles (0 for a line)
  double heading_error_deg = 0;          // heading change minus the target's
  double max_tilt_deg = 0;               // largest tilt of the body from upright over the motion
  double settle_speed = 0;               // [m/s] fastest node speed of the starting state
  std::string settle_note;               // set when the robot had not come to rest before the gait
  // gait discovery, when it ran (opt/discovery.hpp)
  double discovery_seconds = 0;
  int discovery_evaluations = 0;
  std::string discovery_origin;          // which candidate started Gauss-Newton
  std::string verdict;                   // in words: walks (how fast against the target), turns, or no gait found
  // the continuation towards a sharp turn, when it ran (OptimizerOptions::turn_per_stage_deg)
  std::optional<ContinuationReport> continuation;
};

std::string fnv1a_hex(const std::string& bytes);
std::string result_to_json(const ResultRecord& r);
Result<ResultRecord> parse_result_json(const std::string& text, const std::string& source = "result");
Status save_result(const std::string& path, const ResultRecord& r);  // atomic
Result<ResultRecord> load_result(const std::string& path);
// CSV of the motor trajectories: step,time,<motor>,...,<motor>_post,...
std::string result_controls_csv(const ResultRecord& r);

}  // namespace sinew
