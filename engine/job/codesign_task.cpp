#include "job/codesign_task.hpp"

#include <chrono>
#include <cstdio>
#include <string>

#include "control/parameterization.hpp"
#include "model/compile.hpp"
#include "sim/simulator.hpp"

namespace sinew {
namespace {


// codesign()'s stop, in the optimizer's words (CodesignResult::stop)
OptimizerStop codesign_stop(const std::string& stop) {
  auto starts = [&](const char* p) { return stop.rfind(p, 0) == 0; };
  if (starts("cancelled")) return OptimizerStop::kCancelled;
  if (starts("converged")) return OptimizerStop::kConverged;
  if (starts("stationary")) return OptimizerStop::kStationary;
  if (starts("no decrease")) return OptimizerStop::kNoDecrease;
  if (starts("derivatives failed")) return OptimizerStop::kDerivativesFailed;
  return OptimizerStop::kIterationLimit;
}

}  // namespace

Result<CodesignTaskOutcome> run_codesign_task(const OptimizeTaskRequest& request, const CodesignOptions& options,
                                              const CodesignTaskSink& sink, const std::atomic<bool>* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  const GaitSettings& gait = request.gait;
  if (request.spec.cables.empty())
    return Error::invalid("co-design moves cable points, and the robot has no cables: add a cable first");
  // the body mesh: the request's, else the robot file's
  std::shared_ptr<const TetMesh> mesh = request.mesh;
  if (!mesh) {
    auto loaded = load_body_mesh(request.spec);
    if (!loaded) return loaded.error();
    mesh = std::make_shared<const TetMesh>(std::move(*loaded));
  }
  // the start design, prepared as a control-only run prepares it
  auto prepared = prepare_optimization(request.spec, mesh.get(), gait, request.warm_keyframes, cancel,
                                       request.warm_motor_names);
  if (!prepared) return prepared.error();
  if (sink.prepared) sink.prepared(*prepared);
  auto cancelled = [&] { return cancel && cancel->load(); };
  if (cancelled()) return Error{ErrorCode::kCancelled, "cancelled before the first rollout"};

  // gait discovery from the default start, as a control-only run does
  const OptimizerOptions oo = optimizer_options_for(gait, request.warm_keyframes.has_value(), request.threads);
  Eigen::VectorXd z0 = prepared->z0;
  std::optional<DiscoveryReport> discovery;
  if (oo.discover) {
    DiscoveryOptions d = oo.discovery;
    d.cancel = cancel;
    auto found = discover_gait(prepared->problem, *prepared->param, z0, d, sink.discovery);
    if (!found) return found.error();
    if (found->cancelled || cancelled()) return Error{ErrorCode::kCancelled, "cancelled during gait discovery"};
    discovery = *found;
    z0 = found->z;
  }

  // never less than discovery found, as a control-only run: against a target discovery could not
  // keep up with, the joint run tracks the path's pace (a free COM offset) rather than its position
  // (kPacedBelow above); the objective reported is the gait's own
  GaitSettings run_gait = gait;
  bool paced = false;
  if (discovery && !gait.com_offset_free && gait.target.speed > 0 &&
      discovery->speed * prepared->model->body_length / 60 < kPacedBelow * gait.target.speed) {
    run_gait.com_offset_free = true;
    paced = true;
  }

  // the joint iterations
  CodesignOptions co = options;
  co.max_iterations = gait.iterations;
  co.threads = request.threads;
  co.cancel = cancel;
  co.on_iteration = sink.iteration;
  auto cd = codesign(request.spec, *mesh, run_gait, z0, co);
  if (!cd) return cd.error();
  if (paced) cd->objective = evaluate_objective(*cd->model, cd->trajectory, cd->targets, gait);

  // the found design's result, as a control-only run reports its own
  CodesignTaskOutcome out;
  const Model& found = *cd->model;
  const ControlParameterization param(found, gait.timing, gait.symmetric);
  OptimizationProblem problem = prepared->problem;
  problem.model = cd->model;
  problem.rest_state = cd->rest_state;
  problem.targets = cd->targets;
  OptimizationResult& r = out.result;
  r.z = cd->z;
  r.controls = cd->controls;
  r.controls_post =
      gait.mode == ControlMode::kContraction ? zero_slack_controls(found, r.controls, cd->trajectory.states) : r.controls;
  r.trajectory = cd->trajectory;
  r.objective = cd->objective;
  r.discovery = discovery;
  r.paced_by_discovery = paced;
  r.stop = codesign_stop(cd->stop);
  r.stop_detail = r.stop == OptimizerStop::kDerivativesFailed
                      ? "co-design: " + cd->stop.substr(std::string("derivatives failed: ").size())
                      : "co-design of the cable points";
  for (const CodesignIteration& it : cd->iterations) r.iterations.push_back(iteration_report(it));
  // cycles 1-2 and 3-4 with the cycle played four times
  {
    Simulator sim(cd->model);
    const Trajectory four =
        rollout(sim, cd->rest_state, cd->rest_state, repeat_cycles(r.controls, gait.timing, 4), {}, gait.mode);
    if (four.ok()) {
      r.speed_cycles_12 = speed_over_cycles(found, four, gait.timing, 1, 2, &gait.target);
      r.speed_cycles_34 = speed_over_cycles(found, four, gait.timing, 3, 4, &gait.target);
    } else {
      r.sustained_failure = "the four-cycle rollout did not simulate";
    }
  }
  r.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.mean_iteration_seconds = cd->mean_iteration_seconds;
  r.mean_sensitivity_seconds = cd->mean_sensitivity_seconds;
  {
    double rollout_sum = 0;
    int n = 0;
    for (size_t i = 1; i < cd->iterations.size(); ++i, ++n) rollout_sum += cd->iterations[i].rollout_seconds;
    r.mean_rollout_seconds = n ? rollout_sum / n : 0;
  }
  out.record = make_result_record(found, gait, param, problem, r, request.source);
  out.prepared = std::move(*prepared);
  out.codesign = std::move(*cd);
  return out;
}

std::string codesign_progress_text(const CodesignIteration& it, int max_iterations) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "co-design iteration %d of at most %d: objective %.5e (gait %.5e, regularizer %.3e)%s, largest point move "
                "%.2f mm, %d rebound, %d trial%s, %.2f s (sensitivities %.2f s)",
                it.iteration, max_iterations, it.objective, it.gait_objective, it.regularizer,
                it.accepted ? "" : " not improved", it.max_point_move * 1e3, it.rebound, it.trials,
                it.trials == 1 ? "" : "s", it.seconds, it.sensitivity_seconds);
  return buf;
}

}  // namespace sinew
