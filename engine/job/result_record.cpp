#include "job/result_record.hpp"

#include <algorithm>
#include <limits>

namespace sinew {
namespace {

// the most any node that touched the ground at the start (within 0.5 mm of the lowest) rose
// above where it started [m]; -1 for an empty motion
double foot_lift(const Model& model, const Trajectory& tr) {
  if (tr.states.empty()) return -1;
  const Eigen::VectorXd& x0 = tr.states.front();
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < model.num_nodes(); ++i) lowest = std::min(lowest, x0[3 * i + 1]);
  double lift = 0;
  for (int i = 0; i < model.num_nodes(); ++i) {
    if (x0[3 * i + 1] > lowest + 5e-4) continue;
    for (const auto& x : tr.states) lift = std::max(lift, x[3 * i + 1] - x0[3 * i + 1]);
  }
  return lift;
}

}  // namespace

ResultRecord make_result_record(const Model& model, const GaitSettings& gait, const ControlParameterization& param,
                                const OptimizationProblem& problem, const OptimizationResult& result,
                                const ResultSource& source) {
  ResultRecord rec;
  rec.robot_path = source.robot_path;
  rec.robot_name = model.name;
  rec.robot_hash = fnv1a_hex(source.robot_bytes);
  rec.gait_name = gait.name;
  rec.gait = gait;
  rec.dt = model.time_step;
  rec.mode = gait.mode;
  for (const auto& m : model.motors) rec.motor_names.push_back(m.name);
  rec.controls = result.controls;
  rec.controls_post = result.controls_post;
  rec.z = result.z;
  rec.keyframes = param.keyframes(result.z);
  rec.symmetric = gait.symmetric;
  rec.iterations = result.iterations;
  rec.stop_reason = result.stop_message();
  rec.rollout_seconds = result.mean_rollout_seconds;
  rec.sensitivity_seconds = result.mean_sensitivity_seconds;
  rec.iteration_seconds = result.mean_iteration_seconds;
  rec.total_seconds = result.total_seconds;
  for (const auto& x : result.trajectory.states) rec.com.push_back(center_of_mass(model, x));
  rec.target = problem.targets;
  rec.body_length = model.body_length;
  rec.speed_body_lengths_per_min = speed_body_lengths_per_minute(model, result.trajectory, gait.timing, &gait.target);
  rec.heading_change_deg = heading_change_deg(model, result.trajectory, gait.timing);
  rec.objective = result.objective.total;
  for (const auto& t : result.objective.terms) rec.objective_terms[t.name] = t.value;
  rec.speed_cycles_1_2 = result.speed_cycles_12;
  rec.speed_cycles_3_4 = result.speed_cycles_34;
  rec.target_heading_change_deg = target_heading_change_deg(gait.target, gait.timing, model.time_step);
  rec.heading_error_deg = rec.heading_change_deg - rec.target_heading_change_deg;
  for (const auto& x : result.trajectory.states) rec.max_tilt_deg = std::max(rec.max_tilt_deg, tilt_deg(model, x));
  rec.settle_speed = problem.settle_speed;
  rec.settle_note = problem.settle_note;
  if (result.discovery) {
    rec.discovery_seconds = result.discovery->seconds;
    rec.discovery_evaluations = result.discovery->evaluations;
    rec.discovery_origin = result.discovery->best_origin;
  }
  rec.continuation = result.continuation;
  GaitVerdictInputs vi;
  vi.target_speed = gait.target.speed;
  vi.speed = rec.speed_body_lengths_per_min * model.body_length / 60;
  vi.target_heading_change_deg = rec.target_heading_change_deg;
  vi.heading_change_deg = rec.heading_change_deg;
  if (result.discovery) {
    vi.discovery_evaluations = result.discovery->evaluations;
    vi.discovery_origin = result.discovery->best_origin;
    vi.discovery_speed = result.discovery->speed * model.body_length / 60;
  }
  vi.optimized = gait.iterations > 0 || result.discovery.has_value();  // 0 iterations: only evaluated
  vi.max_tilt_deg = rec.max_tilt_deg;
  vi.tilt_bound_deg = gait.tilt_weight > 0 ? gait.max_tilt_deg : 180;
  vi.speed_cycles_12 = result.speed_cycles_12;
  vi.speed_cycles_34 = result.speed_cycles_34;
  vi.foot_lift = foot_lift(model, result.trajectory);
  vi.paced_by_discovery = result.paced_by_discovery;
  vi.kept_discovery = result.kept_discovery;
  rec.verdict = gait_verdict(vi);
  return rec;
}

}  // namespace sinew
