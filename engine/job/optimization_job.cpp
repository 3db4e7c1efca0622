#include "job/optimization_job.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>


namespace sinew {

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
  if (request.codesign) return run_codesign(request);
  const std::atomic<bool>* cancel = &worker_.cancel_flag();
  // the worker's own working snapshot; every publish hands out an immutable copy
  OptimizationSnapshot work;
  work.design_revision = request.design_revision;
  auto publish_copy = [&](JobState state, std::string message) {
    work.state = state;
    work.message = std::move(message);
    worker_.publish(std::make_shared<OptimizationSnapshot>(work));
  };
  const GaitSettings& gait = request.gait;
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
  std::shared_ptr<const ControlParameterization> param;
  OptimizeTaskSink sink;
  sink.prepared = [&](const PreparedOptimization& p) {
    work.model = p.model;
    work.targets = p.problem.targets;
    param = p.param;
    if (!cancel->load()) publish_copy(JobState::kRunning, "initial rollout");  // or gait discovery: its progress follows
  };
  sink.discovery = [&](const DiscoveryProgress& p) { publish_copy(JobState::kRunning, discovery_progress_text(p)); };
  sink.iteration = [&](const IterationReport& r, const Eigen::VectorXd& z, const Trajectory& best) {
    if (r.iteration == 0) put_away();
    shown = r.stage;
    const double speed = speed_body_lengths_per_minute(*work.model, best, gait.timing, &gait.target);
    work.iterations.push_back(r);
    work.speeds.push_back(speed);
    work.best = std::make_shared<const Trajectory>(best);
    work.controls = param->controls(z);
    publish_copy(JobState::kRunning, iteration_progress_text(r, speed, gait.iterations));
  };
  auto out = run_optimize_task(request, sink, cancel);
  if (!out) {
    publish_copy(out.error().code == ErrorCode::kCancelled ? JobState::kCancelled : JobState::kFailed,
                 out.error().message);
    return;
  }
  const OptimizationResult& res = out->result;
  work.best = std::make_shared<const Trajectory>(res.trajectory);
  work.controls = res.controls;
  work.result = std::make_shared<const ResultRecord>(std::move(out->record));
  const bool cancelled = res.stop == OptimizerStop::kCancelled;
  std::string msg = cancelled ? std::string("cancelled; best result so far kept") : "done: " + res.stop_message();
  if (const auto& c = res.continuation) {
    // the history shown is the kept run's: its iterations are the result's
    const int kept = res.iterations.empty() ? 0 : res.iterations.front().stage;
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

namespace sinew {

// the cables of a model at rest, point by point [m]
static std::vector<std::vector<Eigen::Vector3d>> rest_cables(const Model& m) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  const Eigen::VectorXd X = m.rest_positions();
  for (int c = 0; c < static_cast<int>(m.cables.size()); ++c) out.push_back(cable_point_positions(m, c, X));
  return out;
}

void OptimizationJob::run_codesign(const OptimizationRequest& request) {
  const std::atomic<bool>* cancel = &worker_.cancel_flag();
  OptimizationSnapshot work;
  work.design_revision = request.design_revision;
  work.codesign = true;
  auto publish_copy = [&](JobState state, std::string message) {
    work.state = state;
    work.message = std::move(message);
    worker_.publish(std::make_shared<OptimizationSnapshot>(work));
  };
  const GaitSettings& gait = request.gait;
  std::vector<std::vector<Eigen::Vector3d>> start;  // the cables where they started
  auto show_design = [&](const Model& m) {
    work.design_cables = rest_cables(m);
    if (start.empty()) start = work.design_cables;
    work.max_point_displacement = 0;
    for (size_t c = 0; c < start.size() && c < work.design_cables.size(); ++c)
      for (size_t i = 0; i < start[c].size() && i < work.design_cables[c].size(); ++i)
        work.max_point_displacement = std::max(work.max_point_displacement, (work.design_cables[c][i] - start[c][i]).norm());
  };
  CodesignTaskSink sink;
  sink.prepared = [&](const PreparedOptimization& p) {
    work.model = p.model;
    work.targets = p.problem.targets;
    show_design(*p.model);
    if (!cancel->load()) publish_copy(JobState::kRunning, "co-design: initial rollout");
  };
  sink.discovery = [&](const DiscoveryProgress& p) { publish_copy(JobState::kRunning, discovery_progress_text(p)); };
  sink.iteration = [&](const CodesignIteration& it) {
    if (!it.model || !it.trajectory) return;
    // the design reached and its motion: the viewport draws the cables where they are now
    work.model = it.model;
    const ControlParameterization param(*it.model, gait.timing, gait.symmetric);
    work.controls = param.controls(it.z);
    work.best = std::make_shared<const Trajectory>(*it.trajectory);
    if (!work.best->states.empty()) {
      // the gait's targets start at the settled COM, which moves with the design
      work.targets = target_com(gait.target, center_of_mass(*it.model, work.best->states.front()), gait.timing,
                                it.model->time_step);
    }
    show_design(*it.model);
    work.iterations.push_back(iteration_report(it));
    work.speeds.push_back(speed_body_lengths_per_minute(*it.model, *work.best, gait.timing, &gait.target));
    char moved[80];
    std::snprintf(moved, sizeof moved, "; points moved up to %.1f mm", work.max_point_displacement * 1e3);
    publish_copy(JobState::kRunning, codesign_progress_text(it, gait.iterations) + moved);
  };
  auto out = run_codesign_task(request, request.codesign_options, sink, cancel);
  if (!out) {
    publish_copy(out.error().code == ErrorCode::kCancelled ? JobState::kCancelled : JobState::kFailed,
                 out.error().message);
    return;
  }
  const CodesignResult& cd = out->codesign;
  work.model = cd.model;
  work.best = std::make_shared<const Trajectory>(cd.trajectory);
  work.controls = cd.controls;
  work.targets = cd.targets;
  show_design(*cd.model);
  work.result = std::make_shared<const ResultRecord>(std::move(out->record));
  work.found_spec = std::make_shared<const RobotSpec>(cd.found_spec);
  work.design_notes = cd.notes;
  const bool cancelled = out->result.stop == OptimizerStop::kCancelled;
  char moved[120];
  std::snprintf(moved, sizeof moved, "; cable points moved up to %.1f mm: accept or discard the new cables",
                work.max_point_displacement * 1e3);
  publish_copy(cancelled ? JobState::kCancelled : JobState::kFinished,
               (cancelled ? std::string("best design so far kept") : "done: " + out->result.stop_message()) + moved);
}

}  // namespace sinew
