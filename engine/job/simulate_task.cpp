#include "job/simulate_task.hpp"

#include <chrono>
#include <cstdio>

#include "model/compile.hpp"
#include "sim/stand_check.hpp"

namespace sinew {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Result<SimulateTaskOutcome> run_simulate_task(const SimulateTaskRequest& request, const SimulateTaskSink& sink,
                                              const std::atomic<bool>* cancel) {
  auto compiled = compile_model(request.spec);
  if (!compiled)
    return Error{compiled.error().code, (request.robot_path.empty() ? "" : request.robot_path + ": ") +
                                            compiled.error().message + " (fix the robot file, then try again)"};
  SimulateTaskOutcome out;
  out.model = *compiled;
  const Model& model = *out.model;
  out.steps = request.steps > 0 ? request.steps : model.default_steps;
  Eigen::MatrixXd controls;
  ControlMode mode = ControlMode::kContraction;
  int controls_length = 0;
  if (!request.controls_path.empty()) {
    Result<ControlSequence> seq = load_controls(request.controls_path);
    if (!seq) return seq.error();
    controls_length = seq->length();
    if (request.steps <= 0 && controls_length > 0) out.steps = controls_length;
    Result<Eigen::MatrixXd> u = match_controls(*seq, model, out.steps, request.controls_path);
    if (!u) return u.error();
    controls = std::move(*u);
    mode = seq->mode;
  } else {
    controls = Eigen::MatrixXd::Zero(out.steps, model.num_motors());
  }
  if (sink.loaded) sink.loaded(model, out.steps, controls_length);

  Simulator sim(out.model);
  Eigen::VectorXd x0 = model.rest_positions();
  if (request.settle) {
    const auto t0 = std::chrono::steady_clock::now();
    const SettleResult settled = settle(sim, x0, 400, 1e-4, cancel);
    if (settled.cancelled) return Error{ErrorCode::kCancelled, "cancelled while settling"};
    // a body that squashed (its centre of mass down by 30% of its height), fell over or did not settle did not stand
    if (!stood_enough(classify_settling(model, settled)))
      return Error::solver("settling under gravity failed: " + settle_failure_message(model, settled));
    x0 = settled.x;
    if (sink.settled) sink.settled(settled, seconds_since(t0));
  }

  RolloutOptions ro;
  ro.on_step = [&](int k, const StepReport& r) {
    if (sink.step) sink.step(k, r);
    return !(cancel && cancel->load());
  };
  if (sink.rolling_out) sink.rolling_out(out.steps);
  const auto t0 = std::chrono::steady_clock::now();
  out.trajectory = rollout(sim, x0, x0, controls, ro, mode);
  out.rollout_seconds = seconds_since(t0);
  out.record = make_trajectory_record(model, out.trajectory, request.robot_path, out.steps);
  return out;
}

std::string failed_step_message(const SimulateTaskOutcome& o) {
  if (o.trajectory.failed_step <= 0) return "";
  const StepReport& r = o.trajectory.reports[static_cast<size_t>(o.trajectory.failed_step - 1)];
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "step %d of %d did not converge: %s (residual %.3g after %d Newton iterations). The trajectory up to "
                "it was saved. Try smaller or smoother controls, a smaller simulation.time_step, or more "
                "simulation.max_newton_iterations in the robot file",
                o.trajectory.failed_step, o.steps, to_string(r.status), r.residual, r.iterations);
  return buf;
}

}  // namespace sinew
