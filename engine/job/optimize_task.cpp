#include "job/optimize_task.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/atomic_file.hpp"
#include "model/compile.hpp"
#include "opt/gait.hpp"

namespace sinew {

Result<PreparedOptimization> prepare_optimization(const RobotSpec& spec, const TetMesh* mesh, const GaitSettings& gait,
                                                  const std::optional<Eigen::MatrixXd>& warm_keyframes,
                                                  const std::atomic<bool>* cancel,
                                                  const std::vector<std::string>& warm_motor_names) {
  // the gait's incline is gravity rotated: compile the robot with it
  RobotSpec s = spec;
  s.ground.incline_deg = gait.incline_deg;
  auto model = mesh ? compile_model(s, *mesh) : compile_model(s);
  if (!model) return model.error();
  PreparedOptimization out;
  out.model = *model;
  auto param = std::make_shared<ControlParameterization>(**model, gait.timing, gait.symmetric);
  if (gait.mode == ControlMode::kTension) param->set_uniform_bounds(0.0, gait.max_tension);
  out.param = param;
  if (warm_keyframes) {
    if (warm_keyframes->rows() != (*model)->num_motors() || warm_keyframes->cols() != gait.timing.keyframes)
      return Error::invalid("the warm start's keyframes (" + std::to_string(warm_keyframes->rows()) + " motors x " +
                            std::to_string(warm_keyframes->cols()) + ") do not fit this gait (" +
                            std::to_string((*model)->num_motors()) + " x " + std::to_string(gait.timing.keyframes) +
                            "); start without it");
    if (!warm_motor_names.empty())
      for (int m = 0; m < (*model)->num_motors(); ++m)
        if (m >= static_cast<int>(warm_motor_names.size()) || warm_motor_names[m] != (*model)->motors[m].name)
          return Error::invalid("the warm start's motor " + std::to_string(m) + " is '" +
                                (m < static_cast<int>(warm_motor_names.size()) ? warm_motor_names[m] : "") +
                                "', this robot's is '" + (*model)->motors[m].name + "'; start without it");
    out.z0 = param->parameters_from_keyframes(*warm_keyframes);
  } else {
    auto z0 = initial_parameters(**model, *param, gait);
    if (!z0) return z0.error();
    out.z0 = *z0;
  }
  auto problem = make_problem(*model, gait, cancel);
  if (!problem) return problem.error();
  out.problem = std::move(*problem);
  return out;
}

OptimizerOptions optimizer_options_for(const GaitSettings& gait, bool warm_start, int threads) {
  OptimizerOptions opt;
  opt.max_iterations = gait.iterations;
  opt.sensitivity_threads = threads;
  opt.discover = !warm_start && gait.initial_keyframes.empty();
  opt.discovery.seed = static_cast<unsigned>(gait.search_seed);
  opt.discovery.generations = gait.search_generations;
  opt.discovery.threads = threads;
  return opt;
}

Result<OptimizeTaskOutcome> run_optimize_task(const OptimizeTaskRequest& request, const OptimizeTaskSink& sink,
                                              const std::atomic<bool>* cancel) {
  auto prepared = prepare_optimization(request.spec, request.mesh.get(), request.gait, request.warm_keyframes, cancel,
                                       request.warm_motor_names);
  if (!prepared) return prepared.error();
  if (sink.prepared) sink.prepared(*prepared);
  if (cancel && cancel->load()) return Error{ErrorCode::kCancelled, "cancelled before the first rollout"};
  OptimizerOptions opt = optimizer_options_for(request.gait, request.warm_keyframes.has_value(), request.threads);
  opt.method = request.method;
  if (!request.quasi_newton_handover) opt.quasi_newton_below = 0;
  if (request.turn_per_stage_deg) opt.turn_per_stage_deg = *request.turn_per_stage_deg;
  opt.on_discovery = sink.discovery;
  opt.on_iteration = sink.iteration;
  opt.cancel = cancel;
  auto res = optimize(prepared->problem, *prepared->param, prepared->z0, opt);
  if (!res) return res.error();
  OptimizeTaskOutcome out;
  out.record = make_result_record(*prepared->model, request.gait, *prepared->param, prepared->problem, *res,
                                  request.source);
  out.prepared = std::move(*prepared);
  out.result = std::move(*res);
  return out;
}

Status load_warm_start(const std::string& result_path, OptimizeTaskRequest& request) {
  auto prior = load_result(result_path);
  if (!prior) return prior.error();
  request.warm_keyframes = prior->keyframes;
  request.warm_motor_names = prior->motor_names;
  return ok_status();
}

Status save_optimization_result(const std::string& path, const ResultRecord& record, std::string* csv_path) {
  if (Status st = save_result(path, record); !st) return st;
  const std::string csv = std::filesystem::path(path).replace_extension(".csv").string();
  if (csv_path) *csv_path = csv;
  return write_file_atomic(csv, result_controls_csv(record));
}

std::string discovery_progress_text(const DiscoveryProgress& p) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "gait discovery: %s %d, %d rollouts (%d did not simulate), best objective %.4e (score %.4e), %.2f BL/min, "
                "%.1f s",
                p.stage.c_str(), p.generation, p.evaluations, p.failed, p.best_objective, p.best_score, p.best_speed,
                p.seconds);
  return buf;
}

std::string stage_text(const IterationReport& r) {
  if (r.stages <= 1) return "";
  char buf[160];
  if (r.stage == 0)
    std::snprintf(buf, sizeof buf, "direct run (then %d continuation stages towards the %.0f degree turn)", r.stages,
                  r.stage_turn_deg);
  else
    std::snprintf(buf, sizeof buf, "continuation stage %d of %d (target turning %.0f degrees)", r.stage, r.stages,
                  r.stage_turn_deg);
  return buf;
}

std::string objective_terms_text(const std::vector<ObjectiveTermValue>& terms) {
  std::string s;
  for (const ObjectiveTermValue& t : terms) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s %.4e", s.empty() ? "" : ", ", t.name.c_str(), t.value);
    s += buf;
  }
  return s;
}

std::string iteration_progress_text(const IterationReport& r, double speed, int max_iterations) {
  char buf[400];
  std::snprintf(buf, sizeof buf, "iteration %d of at most %d: objective %.5e (%s), %.2f BL/min, step %.2e, %d trial%s, %.2f s%s",
                r.iteration, max_iterations, r.objective, objective_terms_text(r.terms).c_str(), speed, r.step_norm,
                r.line_search_trials, r.line_search_trials == 1 ? "" : "s", r.seconds, r.quasi_newton ? " (L-BFGS)" : "");
  const std::string stage = stage_text(r);
  return stage.empty() ? std::string(buf) : stage + ", " + buf;
}

}  // namespace sinew
