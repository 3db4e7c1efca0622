// E) Gauss-Newton on the reference Puppy walk: seconds per iteration (line
// search included), sensitivity pass / rollout, and the analytic Jacobian
// against a finite-difference one at the same number of parameters, all in one run.
#include <chrono>
#include <cstdio>
#include <string>

#include "diff/sensitivity.hpp"
#include "model/compile.hpp"
#include "opt/gait.hpp"
#include "opt/optimizer.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::bench {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

bool run_optimization_bench(const std::string& robots_dir, bool quick) {
  std::printf("\nE) Gauss-Newton on the Puppy walk (robots/puppy.json, gait 'walk')\n");
  auto spec = load_robot(robots_dir + "/puppy.json");
  if (!spec) {
    std::printf("  %s\n", spec.error().message.c_str());
    return false;
  }
  const auto& gaits = spec->gaits;
  if (!gaits.count("walk")) {
    std::printf("  no 'walk' gait in puppy.json\n");
    return false;
  }
  const GaitSettings gait = gaits.at("walk");
  auto model = compile_model(*spec);
  if (!model) {
    std::printf("  %s\n", model.error().message.c_str());
    return false;
  }
  auto problem = make_problem(*model, gait);
  if (!problem) {
    std::printf("  %s\n", problem.error().message.c_str());
    return false;
  }
  const ControlParameterization param(**model, gait.timing, gait.symmetric);
  const int P = param.num_parameters();
  auto initial = initial_parameters(**model, param, gait);
  if (!initial) {
    std::printf("  %s\n", initial.error().message.c_str());
    return false;
  }
  const Eigen::VectorXd z0 = *initial;

  // a few Gauss-Newton iterations from a walking start: gait discovery's structured seeds
  // (no CMA-ES generations; the default start alone does not move, so its steps cost nothing)
  OptimizerOptions opt;
  opt.max_iterations = quick ? 1 : 3;
  opt.relative_tolerance = 0;
  opt.discover = true;
  opt.discovery.generations = 0;
  auto res = optimize(*problem, param, z0, opt);
  if (!res) {
    std::printf("  %s\n", res.error().message.c_str());
    return false;
  }
  // one sensitivity pass and a forward-difference Jacobian at the same z, back to back
  Simulator sim(*model);
  const auto tr0 = Clock::now();
  const Trajectory base = rollout(sim, problem->rest_state, problem->rest_state, param.controls(res->z));
  const double rollout_s = since(tr0);
  const auto ts = Clock::now();
  auto jac = trajectory_sensitivities(*model, base, param);
  const double sens_s = since(ts);
  SensitivityOptions one;
  one.threads = 1;
  const auto t1 = Clock::now();
  auto jac1 = trajectory_sensitivities(*model, base, param, one);
  const double sens1_s = since(t1);
  const int fd_columns = quick ? 2 : P;
  const auto tf = Clock::now();
  for (int p = 0; p < fd_columns; ++p) {
    Eigen::VectorXd z = res->z;
    z[p] += 1e-6;
    const Trajectory t = rollout(sim, problem->rest_state, problem->rest_state, param.controls(z));
    (void)t;
  }
  const double fd_s = since(tf) * P / fd_columns;  // forward differences: one rollout per parameter
  const int its = static_cast<int>(res->iterations.size()) - 1;
  std::printf("  %d nodes, %d parameters (%s), %d steps\n", (*model)->num_nodes(), P,
              gait.symmetric ? "symmetric" : "asymmetric", gait.timing.total_steps());
  if (res->discovery)
    std::printf("  %-46s %8.2f s   (%d rollouts; start: %s, %.2f BL/min)\n", "structured seeds of gait discovery",
                res->discovery->seconds, res->discovery->evaluations, res->discovery->best_origin.c_str(),
                res->discovery->speed);
  std::printf("  %-46s %8.2f s   (target <= 6 s; the paper: about 120 s)\n", "seconds per Gauss-Newton iteration",
              res->mean_iteration_seconds);
  std::printf("  %-46s %8.3f s\n", "rollout", rollout_s);
  std::printf("  %-46s %8.3f s   (%d exact factorizations on %d workers)\n", "sensitivity pass", sens_s,
              jac ? jac->factorizations : -1, SensitivityOptions{}.threads);
  std::printf("  %-46s %8.3f s   (parallel speed-up %.2fx)\n", "sensitivity pass on 1 worker", sens1_s, sens1_s / sens_s);
  std::printf("  %-46s %8.2f     (target <= 0.5)\n", "sensitivity pass / rollout", sens_s / rollout_s);
  std::printf("  %-46s %8.3f s   (%s)\n", "finite-difference Jacobian (P forward rollouts)", fd_s,
              fd_columns == P ? "measured" : "extrapolated from 2 columns (--quick)");
  std::printf("  %-46s %8.1fx    (target >= 20x)\n", "analytic speed-up over finite differences", fd_s / sens_s);
  std::printf("  after %d iterations: objective %.4g -> %.4g, speed %.2f body lengths per minute\n", its,
              res->iterations.front().objective, res->objective.total,
              speed_body_lengths_per_minute(**model, res->trajectory, gait.timing, &gait.target));
  return jac.ok() && jac1.ok();
}

}  // namespace sinew::bench
