#include "job/optimization_job.hpp"

#include "model/compile.hpp"

#include <cstdio>
#include <string>
#include <vector>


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

OptimizationJob::OptimizationJob() = default;

OptimizationJob::~OptimizationJob() { cancel_and_wait(); }

Status OptimizationJob::start(OptimizationRequest request) {
  auto s = std::make_shared<OptimizationSnapshot>();
  s->state = JobState::kPreparing;
  s->message = "compiling and settling the robot";
  s->design_revision = request.design_revision;
  const int nice = request.nice_increment;
  return worker_.start(s, nice, [this, r = std::move(request)] { run(r); }, "an optimization",
                       "the design is unchanged (free some memory and start again)");
}

void OptimizationJob::cancel() { worker_.cancel(); }
void OptimizationJob::cancel_and_wait() { worker_.cancel_and_wait(); }
bool OptimizationJob::busy() const { return worker_.busy(); }
std::shared_ptr<const OptimizationSnapshot> OptimizationJob::snapshot() const { return worker_.snapshot(); }

void OptimizationJob::run(const OptimizationRequest& request) {
  const std::atomic<bool>* cancel = &worker_.cancel_flag();
  // the worker's own working snapshot; every publish hands out an immutable copy
  OptimizationSnapshot work;
  work.design_revision = request.design_revision;
  auto publish_copy = [&](JobState state, std::string message) {
    work.state = state;
    work.message = std::move(message);
    worker_.publish(std::make_shared<OptimizationSnapshot>(work));
  };
  auto prepared = prepare_optimization(request.spec, request.mesh.get(), request.gait, request.warm_keyframes, cancel);
  if (!prepared) {
    publish_copy(prepared.error().code == ErrorCode::kCancelled ? JobState::kCancelled : JobState::kFailed,
                 prepared.error().message);
    return;
  }
  work.model = prepared->model;
  work.targets = prepared->problem.targets;
  if (cancel->load()) {
    publish_copy(JobState::kCancelled, "cancelled before the first rollout");
    return;
  }
  publish_copy(JobState::kRunning, "initial rollout");  // or gait discovery: its progress follows

  const Model& model = *prepared->model;
  const GaitSettings& gait = request.gait;
  OptimizerOptions opt = optimizer_options_for(gait, request.warm_keyframes.has_value(), request.sensitivity_threads);
  opt.method = request.method;
  opt.cancel = cancel;
  opt.on_discovery = [&](const DiscoveryProgress& p) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "gait discovery: %s %d, %d rollouts (%d did not simulate), best %.3g, %.2f BL/min",
                  p.stage.c_str(), p.generation, p.evaluations, p.failed, p.best_objective, p.best_speed);
    publish_copy(JobState::kRunning, msg);
  };
  // each run of a continuation towards a sharp turn has its own history (its objective is on
  // other targets): the snapshot shows the run under way and, at the end, the run kept
  struct History {
    std::vector<IterationReport> iterations;
    std::vector<double> speeds;
  };
  std::vector<History> runs;  // by stage: the runs before the one under way
  int shown = -1;              // the stage of the history in `work`
  auto put_away = [&] {
    if (shown < 0) return;
    if (runs.size() <= static_cast<size_t>(shown)) runs.resize(shown + 1);
    runs[shown] = {std::move(work.iterations), std::move(work.speeds)};
    work.iterations.clear();
    work.speeds.clear();
    shown = -1;
  };
  opt.on_iteration = [&](const IterationReport& r, const Eigen::VectorXd& z, const Trajectory& best) {
    if (r.iteration == 0) put_away();
    shown = r.stage;
    work.iterations.push_back(r);
    work.speeds.push_back(speed_body_lengths_per_minute(model, best, gait.timing, &gait.target));
    work.best = std::make_shared<const Trajectory>(best);
    work.controls = prepared->param->controls(z);
    std::string msg = "iteration " + std::to_string(r.iteration) + " of at most " + std::to_string(gait.iterations);
    if (r.stages > 1) {
      char stage[120];
      if (r.stage == 0)
        std::snprintf(stage, sizeof stage, "direct run (then %d continuation stages towards the %.0f degree turn), ",
                      r.stages, r.stage_turn_deg);
      else
        std::snprintf(stage, sizeof stage, "continuation stage %d of %d (target turning %.0f degrees), ", r.stage,
                      r.stages, r.stage_turn_deg);
      msg = stage + msg;
    }
    publish_copy(JobState::kRunning, msg);
  };
  auto res = optimize(prepared->problem, *prepared->param, prepared->z0, opt);
  if (!res) {
    publish_copy(res.error().code == ErrorCode::kCancelled ? JobState::kCancelled : JobState::kFailed,
                 res.error().message);
    return;
  }
  work.best = std::make_shared<const Trajectory>(res->trajectory);
  work.controls = res->controls;
  work.result = std::make_shared<const ResultRecord>(
      make_result_record(model, gait, *prepared->param, prepared->problem, *res, request.source));
  const bool cancelled = res->stop == OptimizerStop::kCancelled;
  std::string msg = cancelled ? std::string("cancelled; best result so far kept") : "done: " + res->stop_message();
  if (const auto& c = res->continuation) {
    // the history shown is the kept run's: its iterations are the result's
    const int kept = res->iterations.empty() ? 0 : res->iterations.front().stage;
    if (shown != kept) {
      put_away();
      if (static_cast<size_t>(kept) < runs.size()) {
        work.iterations = std::move(runs[kept].iterations);
        work.speeds = std::move(runs[kept].speeds);
      }
    }
    char buf[200];
    const double last = c->stages.empty() ? 0.0 : c->stages.back().heading_change_deg;
    std::snprintf(buf, sizeof buf, "; %s result kept (heading change: direct run %.1f deg, continuation in %d stages %.1f deg)",
                  c->kept ? "the continuation's" : "the direct run's", c->direct_heading_change_deg,
                  static_cast<int>(c->stages.size()), last);
    msg += buf;
  }
  publish_copy(cancelled ? JobState::kCancelled : JobState::kFinished, msg);
}

}  // namespace sinew
