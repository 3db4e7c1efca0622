// J) Factorization reuse (sinew_bench --only reuse): could the sensitivity pass use the
// rollout's Newton factorizations instead of factorizing every step's exact Hessian again?
// Newton's last factorization in a step is of the iterate before its last update, never
// of the converged state x_k (the step after it moves x), so reuse needs the rollout to
// factorize at x_k as well (NewtonOptions::factorize_at_convergence), and the pass to keep
// one factor per step. This measures both sides on the shipped walk (robots/
// puppy_walk_result.json's keyframes) on the Puppy and the fine Puppy:
//   - the rollout as the optimizer runs it, and with the extra factorization at convergence
//     (which also serves as the next step's first preconditioner);
//   - the sensitivity pass on 1 worker (sequential, so its factorization share is its cost)
//     and on 2 (as the optimizer runs it: factorizations overlap the recurrence);
//   - the memory one factor per step would take.
#include <cstdio>
#include <string>

#include "control/parameterization.hpp"
#include "diff/sensitivity.hpp"
#include "io/result_io.hpp"
#include "model/compile.hpp"
#include "sim/rollout.hpp"
#include "spec/robot_spec.hpp"

#include "measure.hpp"

namespace sinew::bench {
namespace {
bool reuse_on(const std::string& robot_path, const std::string& result_path, const char* label) {
  auto spec = load_robot(robot_path);
  if (!spec) {
    std::printf("  %s: %s\n", label, spec.error().message.c_str());
    return false;
  }
  auto result = load_result(result_path);
  if (!result) {
    std::printf("  %s: %s\n", label, result.error().message.c_str());
    return false;
  }
  auto model = compile_model(*spec);
  if (!model) {
    std::printf("  %s: %s\n", label, model.error().message.c_str());
    return false;
  }
  if (!result->gait) {
    std::printf("  %s: %s carries no gait settings\n", label, result_path.c_str());
    return false;
  }
  const ControlParameterization param(**model, result->gait->timing, result->symmetric);
  if (param.num_parameters() != result->z.size()) {
    std::printf("  %s: the result's %d keyframe parameters do not fit the gait's %d\n", label,
                static_cast<int>(result->z.size()), param.num_parameters());
    return false;
  }
  Simulator sim(*model);
  const SettleResult rest = settle(sim, (*model)->rest_positions());
  if (!succeeded(rest.status)) {
    std::printf("  %s: does not settle (%s)\n", label, to_string(rest.status));
    return false;
  }
  const Eigen::MatrixXd u = param.controls(result->z);

  Trajectory tr;
  sim.options().factorize_at_convergence = false;
  sim.reset_warm_start();
  const RolloutFigures plain = timed_rollout(sim, rest.x, rest.x, u, &tr);
  sim.options().factorize_at_convergence = true;
  sim.reset_warm_start();
  const RolloutFigures extra = timed_rollout(sim, rest.x, rest.x, u);
  sim.options().factorize_at_convergence = false;
  if (plain.converged < plain.steps || extra.converged < extra.steps) {
    std::printf("  %s: the walk does not simulate\n", label);
    return false;
  }
  double pass_s[2] = {0, 0}, pass_fact_s[2] = {0, 0};
  for (int t = 1; t <= 2; ++t) {
    SensitivityOptions so;
    so.threads = t;
    auto jac = trajectory_sensitivities(*model, tr, param, so);
    if (!jac) {
      std::printf("  %s: %s\n", label, jac.error().message.c_str());
      return false;
    }
    pass_s[t - 1] = jac->seconds;
    pass_fact_s[t - 1] = jac->factorization_seconds;
  }
  SparseCholesky chol(*(*model)->pattern);
  BlockMatrix H((*model)->pattern.get());
  step_problem(**model, tr, 1).evaluate(tr.states[1], nullptr, &H);
  chol.factorize(H, (*model)->pinned);
  const double factor_mb = chol.factor_nonzeros() * 8.0 / 1e6;  // values only (CHOLMOD keeps indices besides)
  const int K = tr.steps();

  std::printf("  %s: %d nodes, %d steps, %d parameters\n", label, (*model)->num_nodes(), K, param.num_parameters());
  std::printf("    %-58s %7.2f s  %5.2f Newton it/step  %4.2f factorizations/step (%.2f s)\n",
              "rollout as the optimizer runs it", plain.seconds, plain.newton_mean, plain.factorizations_mean,
              plain.assembly_factor_seconds);
  std::printf("    %-58s %7.2f s  %5.2f Newton it/step  %4.2f + %.2f factorizations/step (%.2f s)\n",
              "rollout factorizing each converged state too", extra.seconds, extra.newton_mean,
              extra.factorizations_mean, extra.converged_factorizations_mean,
              extra.assembly_factor_seconds);
  std::printf("    %-58s %7.2f s  (%.2f s of it factorizing %d exact Hessians)\n", "sensitivity pass, 1 worker",
              pass_s[0], pass_fact_s[0], K);
  std::printf("    %-58s %7.2f s  (%.2f s factorizing, summed over workers)\n", "sensitivity pass, 2 workers (the optimizer's)",
              pass_s[1], pass_fact_s[1]);
  const double now = plain.seconds + pass_s[1];
  // with reuse the pass keeps its recurrence and coupling work (1 worker minus factorizations; 2
  // workers can only overlap the couplings with the solves, at best halving it)
  const double reuse_best = extra.seconds + 0.5 * (pass_s[0] - pass_fact_s[0]);
  std::printf("    %-58s %7.2f s\n", "rollout + pass today", now);
  std::printf("    %-58s %7.2f s  (%.2fx today's)\n", "with reuse, at best (pass without factorizations, halved)",
              reuse_best, reuse_best / now);
  std::printf("    %-58s %7.1f MB  (%.2f MB of factor values per step)\n", "memory to keep one factor per step",
              factor_mb * K, factor_mb);
  std::fflush(stdout);
  return true;
}

}  // namespace

bool run_reuse_bench(const std::string& robots_dir) {
  std::printf("\nJ) Reusing Newton's factorizations in the sensitivity pass (the shipped Puppy walk)\n");
  bool ok = reuse_on(robots_dir + "/puppy.json", robots_dir + "/puppy_walk_result.json", "Puppy");
  ok = reuse_on(robots_dir + "/puppy_fine.json", robots_dir + "/puppy_walk_result.json", "fine Puppy") && ok;
  return ok;
}

}  // namespace sinew::bench
