// sinew --headless optimize ROBOT.json --gait NAME [--iterations N] [--warm-start RESULT.json] --out RESULT.json
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "common/atomic_file.hpp"
#include "job/optimize_task.hpp"
#include "opt/optimizer.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::cli {
namespace {

constexpr const char* kName = "optimize";

struct OptimizeOptions {
  std::string robot, gait, out, warm_start;
  int iterations = -1;
  int threads = 2;
  double turn_per_stage_deg = -1;  // < 0: the optimizer's default
  std::string method = "gauss-newton";
  bool verbose = false;
};

int run_optimize(const OptimizeOptions& o) {
  auto text = read_file(o.robot);
  if (!text) return report_error(kName, text.error());
  Result<RobotSpec> spec = load_robot(o.robot);
  if (!spec) return report_error(kName, spec.error());
  const auto& gaits = spec->gaits;
  if (!gaits.count(o.gait)) {
    std::string names;
    for (const auto& [n, g] : gaits) names += (names.empty() ? "" : ", ") + n;
    return report_error(kName, Error::invalid(o.robot + " has no gait named '" + o.gait + "' (it has: " +
                                              (names.empty() ? "none" : names) + ")"));
  }
  GaitSettings gait = gaits.at(o.gait);
  if (o.iterations >= 0) gait.iterations = o.iterations;
  if (auto st = check_output_file(o.out, "--out"); !st) return report_error(kName, st.error());

  OptimizeTaskRequest req;
  req.spec = *spec;
  req.gait = gait;
  req.threads = o.threads;
  req.method = o.method == "lbfgs" ? OptimizerMethod::kLbfgs : OptimizerMethod::kGaussNewton;
  req.quasi_newton_handover = o.method != "gauss-newton-only";
  if (o.turn_per_stage_deg >= 0) req.turn_per_stage_deg = o.turn_per_stage_deg;
  req.source = ResultSource{o.robot, *text};
  if (!o.warm_start.empty()) {
    if (Status st = load_warm_start(o.warm_start, req); !st) return report_error(kName, st.error());
    std::printf("warm start from %s\n", o.warm_start.c_str());
  }
  std::printf("robot '%s', gait '%s': %d steps (%d prep + 2 x %d), %d keyframes, %s, incline %.1f deg; settling\n",
              spec->name.c_str(), gait.name.c_str(), gait.timing.total_steps(), gait.timing.prep_steps,
              gait.timing.cycle_steps, gait.timing.keyframes, gait.symmetric ? "symmetric" : "asymmetric",
              gait.incline_deg);
  std::fflush(stdout);
  std::shared_ptr<const Model> model;
  OptimizeTaskSink sink;
  sink.prepared = [&](const PreparedOptimization& p) {
    model = p.model;
    std::printf("%d nodes, %d parameters%s\n", model->num_nodes(), p.param->num_parameters(),
                p.problem.settle_note.empty() ? "" : ("; " + p.problem.settle_note).c_str());
    std::fflush(stdout);
  };
  sink.discovery = [](const DiscoveryProgress& p) {
    std::printf("%s\n", discovery_progress_text(p).c_str());
    std::fflush(stdout);
  };
  sink.iteration = [&](const IterationReport& r, const Eigen::VectorXd&, const Trajectory& tr) {
    const double speed = speed_body_lengths_per_minute(*model, tr, gait.timing, &gait.target);
    std::printf("%s\n", iteration_progress_text(r, speed, gait.iterations).c_str());
    std::fflush(stdout);
  };
  auto out = run_optimize_task(req, sink);
  if (!out) {
    const Error& e = out.error();
    return report_error(kName, Error{e.code, (o.warm_start.empty() ? o.robot : "--warm-start " + o.warm_start) + ": " + e.message});
  }
  const OptimizationResult* res = &out->result;
  const ResultRecord& rec = out->record;
  if (o.verbose)
    for (const CableModel& c : model->cables)
      std::printf("cable %s: rest length %.1f mm, motor %d (contraction %.1f to %.1f mm)\n", c.name.c_str(),
                  c.assembly_length * 1e3, c.motor, c.motor >= 0 ? model->motors[c.motor].min_contraction * 1e3 : 0.0,
                  c.motor >= 0 ? model->motors[c.motor].max_contraction * 1e3 : 0.0);
  if (o.verbose && res->discovery) {
    std::printf("discovery's structured seeds (score, objective on the screening horizon; speed over its cycles, and its last):\n");
    for (const DiscoveryCandidate& c : res->discovery->seeds)
      std::printf("  %-50s %.4e  %.4e (%s)  %6.2f BL/min, last cycle %6.2f\n", c.origin.c_str(), c.score, c.objective,
                  objective_terms_text(c.terms).c_str(), c.speed, c.speed_last_cycle);
  }
  std::string csv_path;
  if (auto st = save_optimization_result(o.out, rec, &csv_path); !st) return report_error(kName, st.error());

  const int its = static_cast<int>(res->iterations.size()) - 1;
  std::printf("\n%s after %d iteration%s (%s)\n", its > 0 ? "done" : "evaluated", its, its == 1 ? "" : "s",
              res->stop_message().c_str());
  std::printf("  objective %.5e (%s)\n", res->objective.total, objective_terms_text(res->objective.terms).c_str());
  std::printf("  speed over the cyclic phase: %.2f body lengths per minute (%.1f mm/s)\n", rec.speed_body_lengths_per_min,
              rec.speed_body_lengths_per_min * rec.body_length / 60 * 1e3);
  std::printf("  heading change: %.1f deg\n", rec.heading_change_deg);
  if (const auto& c = res->continuation) {
    std::printf("  direct run: objective %.5e, heading change %.1f deg, %.1f s\n", c->direct_objective,
                c->direct_heading_change_deg, c->direct_seconds);
    for (size_t i = 0; i < c->stages.size(); ++i)
      std::printf("  continuation stage %zu (target turning %.0f deg): %d iterations, objective %.5e, heading change "
                  "%.1f deg, %.1f s\n",
                  i + 1, c->stages[i].target_turn_deg, c->stages[i].iterations, c->stages[i].objective,
                  c->stages[i].heading_change_deg, c->stages[i].seconds);
    if (!c->failure.empty()) std::printf("  the continuation stopped: %s\n", c->failure.c_str());
    std::printf("  kept: %s\n", c->kept ? "the continuation's result (lower objective)" : "the direct run's result");
  }
  std::printf("  %s\n", rec.verdict.c_str());
  std::printf("  seconds per iteration %.2f (rollout %.2f, sensitivity pass %.2f), total %.1f s\n",
              res->mean_iteration_seconds, res->mean_rollout_seconds, res->mean_sensitivity_seconds, res->total_seconds);
  std::printf("  wrote %s and %s\n", o.out.c_str(), csv_path.c_str());
  return kExitOk;
}

}  // namespace

std::function<int()> attach_optimize(CLI::App& app) {
  auto o = std::make_shared<OptimizeOptions>();
  app.add_option("robot", o->robot, "robot file (robots/*.json)")->required()->check(CLI::ExistingFile);
  app.add_option("--gait", o->gait, "gait settings by name, from the robot file's \"gaits\"")->required();
  app.add_option("--out", o->out, "result file (JSON; a CSV of the motor trajectories is written beside it)")->required();
  app.add_option("--iterations", o->iterations, "Gauss-Newton iteration cap (default: the gait's; 0 only evaluates)")
      ->check(CLI::Range(0, 10000));
  app.add_option("--warm-start", o->warm_start, "start from the keyframes of an earlier result file")
      ->check(CLI::ExistingFile);
  app.add_option("--threads", o->threads, "sensitivity workers (default 2)")->check(CLI::Range(1, 8));
  app.add_option("--method", o->method,
                 "gauss-newton (forward sensitivities, the paper's method; L-BFGS takes over when it crawls), "
                 "gauss-newton-only (no hand-over) or lbfgs (adjoint gradients)")
      ->check(CLI::IsMember({"gauss-newton", "gauss-newton-only", "lbfgs"}))
      ->capture_default_str();
  app.add_option("--turn-per-stage", o->turn_per_stage_deg,
                 "a target path that turns further is also optimized in stages (gentler turns first) turning at most "
                 "this many degrees more each, after the direct run, keeping the lower objective (default 30; 0: the "
                 "direct run only)")
      ->check(CLI::Range(0.0, 360.0));
  app.add_flag("--verbose", o->verbose, "also list gait discovery's structured seeds as screened");
  return [o] { return run_optimize(*o); };
}

}  // namespace sinew::cli
