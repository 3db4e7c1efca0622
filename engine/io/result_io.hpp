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

#include "common/field.hpp"
#include "common/json_archive.hpp"
#include "common/result.hpp"
#include "opt/report.hpp"
#include "spec/gait_spec.hpp"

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
  // no operator==: Eigen compares matrices of different sizes only in debug builds
};

// the motors of a result's "controls" block in the control-file format
// ([{"name", "u", "u_post"}, ...]): one column per motor of `u` and `u_post`
template <class Names, class Matrix>
struct MotorColumns {
  Names& names;
  Matrix& u;
  Matrix& u_post;
};
template <class R>
auto motor_columns(R& r) {
  using Names = std::remove_reference_t<decltype((r.motor_names))>;  // const for a const record
  using Matrix = std::remove_reference_t<decltype((r.controls))>;
  return MotorColumns<Names, Matrix>{r.motor_names, r.controls, r.controls_post};
}

// the file's fields, in the order it writes them; "format" and "version" come first
template <class V, FieldsOf<ResultRecord> T>
void visit_fields(V& v, T& r) {
  field_group(v, Field("robot").required(), [&](auto& g) {
    g(Field("path"), r.robot_path);
    g(Field("name"), r.robot_name);
    g(Field("hash_fnv1a64").about("FNV-1a 64 of the robot file's bytes, hex"), r.robot_hash);
    g(Field("body_length").in("m").ge(0), r.body_length);
  });
  field_group(v, Field("gait").required(), [&](auto& g) {
    g(Field("name"), r.gait_name);
    g(Field("settings").about("the gait as the robot file writes it"), r.gait);
  });
  v(Field("iterations"), r.iterations);
  v(Field("stop_reason"), r.stop_reason);
  v(Field("objective"), r.objective);
  field_group(v, Field("timing"), [&](auto& g) {
    g(Field("rollout").in("s"), r.rollout_seconds);
    g(Field("sensitivity_pass").in("s"), r.sensitivity_seconds);
    g(Field("iteration").in("s"), r.iteration_seconds);
    g(Field("total").in("s"), r.total_seconds);
  });
  // a result's numbers feed plots, warm starts and motors: none may be huge
  constexpr const char* kFar = "a position beyond 1e6 m";
  const Field point = Field("").in("m").ge(-1e6, kFar).le(1e6, kFar).shaped("[x, y, z] in metres");
  v(Field(point).rekey("com"), r.com);
  v(Field(point).rekey("target_com"), r.target);
  v(Field("speed_body_lengths_per_min"), r.speed_body_lengths_per_min);
  v(Field("heading_change_deg").in("deg"), r.heading_change_deg);
  v(Field("objective_terms"), r.objective_terms);
  field_group(v, Field("report"), [&](auto& g) {
    g(Field("speed_cycles_1_2_body_lengths_per_min"), r.speed_cycles_1_2);
    g(Field("speed_cycles_3_4_body_lengths_per_min"), r.speed_cycles_3_4);
    g(Field("target_heading_change_deg").in("deg"), r.target_heading_change_deg);
    g(Field("heading_error_deg").in("deg"), r.heading_error_deg);
    g(Field("max_tilt_deg").in("deg"), r.max_tilt_deg);
    g(Field("settle_speed_m_per_s").in("m/s"), r.settle_speed);
    g(Field("settle_note"), r.settle_note);
    g(Field("discovery_seconds").in("s"), r.discovery_seconds);
    g(Field("discovery_evaluations").ge(0), r.discovery_evaluations);
    g(Field("discovery_origin"), r.discovery_origin);
    g(Field("verdict"), r.verdict);
    g(Field("continuation"), r.continuation);
  });
  field_group(v, Field("parameters").required(), [&](auto& g) {
    g(Field("symmetric"), r.symmetric);
    g(Field("z").required(), r.z);
    g(Field("keyframes").shaped("one array of keyframe values per motor"), r.keyframes);
  });
  field_group(v, Field("controls").required(), [&](auto& g) {
    constexpr const char* kStep = "a time step in (0, 1] seconds";
    g(Field("dt").in("s").gt(0, kStep).le(1, kStep).required(), r.dt);
    g(Field("mode"), r.mode);
    auto motors = motor_columns(r);
    g(Field("motors").required(), motors);
  });
}

void archive_read(const Json& j, const std::string& path,
                  MotorColumns<std::vector<std::string>, Eigen::MatrixXd>& out);
Json archive_write(const MotorColumns<const std::vector<std::string>, const Eigen::MatrixXd>& m);

std::string fnv1a_hex(const std::string& bytes);
std::string result_to_json(const ResultRecord& r);
Result<ResultRecord> parse_result_json(const std::string& text, const std::string& source = "result");
Status save_result(const std::string& path, const ResultRecord& r);  // atomic
Result<ResultRecord> load_result(const std::string& path);
// CSV of the motor trajectories: step,time,<motor>,...,<motor>_post,...
std::string result_controls_csv(const ResultRecord& r);

}  // namespace sinew
