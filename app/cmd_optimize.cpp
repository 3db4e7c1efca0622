// sinew --headless optimize ROBOT.json --gait NAME [--iterations N] [--warm-start RESULT.json] --out RESULT.json
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "common/atomic_file.hpp"
#include "io/result_io.hpp"
#include "job/optimization_job.hpp"
#include "job/result_record.hpp"
#include "model/compile.hpp"
#include "opt/gait.hpp"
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

// "com 1.2345e-01, slack 6.7e-02": the objective per term
std::string term_list(const std::vector<ObjectiveTermValue>& terms) {
  std::string s;
  for (const ObjectiveTermValue& t : terms) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s %.4e", s.empty() ? "" : ", ", t.name.c_str(), t.value);
    s += buf;
  }
  return s;
}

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

  std::optional<Eigen::MatrixXd> warm;
  std::vector<std::string> warm_names;
  if (!o.warm_start.empty()) {
    auto prior = load_result(o.warm_start);
    if (!prior) return report_error(kName, prior.error());
    warm = prior->keyframes;
    warm_names = prior->motor_names;
    std::printf("warm start from %s (%s, objective %.4g)\n", o.warm_start.c_str(), prior->gait_name.c_str(), prior->objective);
  }
  std::printf("robot '%s', gait '%s': %d steps (%d prep + 2 x %d), %d keyframes, %s, incline %.1f deg; settling\n",
              spec->name.c_str(), gait.name.c_str(), gait.timing.total_steps(), gait.timing.prep_steps,
              gait.timing.cycle_steps, gait.timing.keyframes, gait.symmetric ? "symmetric" : "asymmetric",
              gait.incline_deg);
  std::fflush(stdout);
  auto prepared = prepare_optimization(*spec, nullptr, gait, warm, nullptr, warm_names);
  if (!prepared) {
    const Error& e = prepared.error();
    return report_error(kName, Error{e.code, (o.warm_start.empty() ? o.robot : "--warm-start " + o.warm_start) + ": " + e.message});
  }
  const auto& model = prepared->model;
  const ControlParameterization& param = *prepared->param;
  const OptimizationProblem& problem_ref = prepared->problem;
  std::printf("%d nodes, %d parameters%s\n", model->num_nodes(), param.num_parameters(),
              problem_ref.settle_note.empty() ? "" : ("; " + problem_ref.settle_note).c_str());
  OptimizerOptions opt = optimizer_options_for(gait, warm.has_value(), o.threads);
  opt.on_discovery = [&](const DiscoveryProgress& p) {
    std::printf("discovery %-6s %2d: %3d rollouts (%d did not simulate)  best score %.5e (objective %.5e)  speed %.2f BL/min  %.1f s\n",
                p.stage.c_str(), p.generation, p.evaluations, p.failed, p.best_score, p.best_objective, p.best_speed, p.seconds);
    std::fflush(stdout);
  };
  opt.method = o.method == "lbfgs" ? OptimizerMethod::kLbfgs : OptimizerMethod::kGaussNewton;
  if (o.method == "gauss-newton-only") opt.quasi_newton_below = 0;
  if (o.turn_per_stage_deg >= 0) opt.turn_per_stage_deg = o.turn_per_stage_deg;
  opt.on_iteration = [&](const IterationReport& r, const Eigen::VectorXd&, const Trajectory& tr) {
    if (r.stages > 1 && r.iteration == 0) {
      if (r.stage == 0)
        std::printf("direct run: the target path turns %.0f degrees; then a continuation in %d stages of at most %.0f "
                    "degrees each, from the same start (the lower objective is kept)\n",
                    r.stage_turn_deg, r.stages, opt.turn_per_stage_deg);
      else
        std::printf("continuation stage %d of %d: the target path %s %.0f degrees\n", r.stage, r.stages,
                    r.stage == r.stages ? "as given, turning" : "partly turned, by", r.stage_turn_deg);
    }
    const double speed = speed_body_lengths_per_minute(*model, tr, gait.timing, &gait.target);
    std::printf("iteration %2d: objective %.5e (%s)  speed %.2f BL/min  step %.2e  %d trial%s  %.2f s%s\n", r.iteration,
                r.objective, term_list(r.terms).c_str(), speed, r.step_norm, r.line_search_trials,
                r.line_search_trials == 1 ? "" : "s", r.seconds, r.quasi_newton ? "  (L-BFGS)" : "");
    std::fflush(stdout);
  };
  auto res = optimize(problem_ref, param, prepared->z0, opt);
  if (!res) return report_error(kName, res.error());
  if (o.verbose)
    for (const CableModel& c : model->cables)
      std::printf("cable %s: rest length %.1f mm, motor %d (contraction %.1f to %.1f mm)\n", c.name.c_str(),
                  c.assembly_length * 1e3, c.motor, c.motor >= 0 ? model->motors[c.motor].min_contraction * 1e3 : 0.0,
                  c.motor >= 0 ? model->motors[c.motor].max_contraction * 1e3 : 0.0);
  if (o.verbose && res->discovery) {
    std::printf("discovery's structured seeds (score, objective on the screening horizon; speed over its cycles, and its last):\n");
    for (const DiscoveryCandidate& c : res->discovery->seeds)
      std::printf("  %-50s %.4e  %.4e (%s)  %6.2f BL/min, last cycle %6.2f\n", c.origin.c_str(), c.score, c.objective,
                  term_list(c.terms).c_str(), c.speed, c.speed_last_cycle);
  }

  const ResultRecord rec = make_result_record(*model, gait, param, problem_ref, *res, ResultSource{o.robot, *text});
  if (auto st = save_result(o.out, rec); !st) return report_error(kName, st.error());
  std::string csv_path = std::filesystem::path(o.out).replace_extension(".csv").string();
  if (auto st = write_file_atomic(csv_path, result_controls_csv(rec)); !st) return report_error(kName, st.error());

  const int its = static_cast<int>(res->iterations.size()) - 1;
  std::printf("\n%s after %d iteration%s (%s)\n", its > 0 ? "done" : "evaluated", its, its == 1 ? "" : "s",
              res->stop_message().c_str());
  std::printf("  objective %.5e (%s)\n", res->objective.total, term_list(res->objective.terms).c_str());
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
