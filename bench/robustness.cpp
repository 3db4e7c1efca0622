// F) Robustness: random smooth control trajectories inside the motors' bounds, from
// the settled rest state, on the shipped robots. Every one should simulate: prints
// failures (and why), Newton iterations and factorizations per step.
// The trajectories are the optimizer's own kind: the gait parameterization (a
// preparatory phase and two cycles of zero-tangent Hermite splines) with every
// keyframe drawn uniformly within its bounds, symmetry off, 4 or 8 keyframes.
#include <chrono>
#include <cstdio>
#include <algorithm>
#include <map>
#include <random>
#include <string>

#include "control/parameterization.hpp"
#include "model/compile.hpp"
#include "sim/rollout.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::bench {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

bool robustness_on(const std::string& path, int count, unsigned seed) {
  auto spec = load_robot(path);
  if (!spec) {
    std::printf("  %s\n", spec.error().message.c_str());
    return false;
  }
  auto model = compile_model(*spec);
  if (!model) {
    std::printf("  %s\n", model.error().message.c_str());
    return false;
  }
  Simulator sim(*model);
  const SettleResult rest = settle(sim, (*model)->rest_positions());
  if (!succeeded(rest.status)) {
    std::printf("  %s: does not settle (%s)\n", spec->name.c_str(), to_string(rest.status));
    return false;
  }
  std::mt19937 rng(seed);
  int failures = 0;
  long steps = 0, iterations = 0, factorizations = 0;
  int max_iterations = 0;
  std::map<std::string, int> causes;
  const auto t0 = Clock::now();
  for (int i = 0; i < count; ++i) {
    GaitTiming timing;
    timing.keyframes = (i % 2 == 0) ? 4 : 8;
    const ControlParameterization param(**model, timing, false);
    const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();
    Eigen::VectorXd z(param.num_parameters());
    for (int p = 0; p < z.size(); ++p) z[p] = std::uniform_real_distribution<double>(lo[p], hi[p])(rng);
    const Trajectory tr = rollout(sim, rest.x, rest.x, param.controls(z));
    for (const StepReport& r : tr.reports) {
      ++steps;
      iterations += r.iterations;
      factorizations += r.factorizations;
      max_iterations = std::max(max_iterations, r.iterations);
    }
    if (!tr.ok()) {
      ++failures;
      const StepReport& r = tr.reports.back();
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s (residual %.3g)", to_string(r.status), r.residual);
      ++causes[to_string(r.status)];
      std::printf("  trajectory %d fails at step %d: %s\n", i, tr.steps(), buf);
    }
  }
  const double s = since(t0);
  std::printf("  %-12s %5d trajectories  %4d failures  %6.2f Newton it/step  %5.2f factorizations/step  "
              "max %d it/step  %ld steps  %.1f s (%.2f s each)\n",
              spec->name.c_str(), count, failures, steps ? double(iterations) / steps : 0.0,
              steps ? double(factorizations) / steps : 0.0, max_iterations, steps, s, count ? s / count : 0.0);
  for (const auto& [cause, n] : causes) std::printf("    %d x %s\n", n, cause.c_str());
  return failures == 0;
}

}  // namespace

bool run_robustness_bench(const std::string& robots_dir, int count) {
  std::printf("\nF) Random smooth in-bounds controls (gait parameterization, keyframes uniform in bounds)\n");
  bool ok = robustness_on(robots_dir + "/tripod.json", count, 1);
  ok = robustness_on(robots_dir + "/puppy.json", count, 2) && ok;
  ok = robustness_on(robots_dir + "/puppy_fine.json", std::max(1, count / 10), 3) && ok;
  return ok;
}

}  // namespace sinew::bench
