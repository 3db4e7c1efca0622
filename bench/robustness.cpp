// F) Robustness: random smooth control trajectories inside the motors' bounds, from
// the settled rest state, on the shipped robots. Every one should simulate: prints
// failures (and why), Newton iterations and factorizations per step.
// The trajectories are the optimizer's own kind: the gait parameterization (a
// preparatory phase and two cycles of zero-tangent Hermite splines) with every
// keyframe drawn uniformly within its bounds, symmetry off, 4 or 8 keyframes; then as
// many again with each keyframe at its lower or its upper bound with probability 1/4 each
// (uniform otherwise): what a search's samples projected onto the bounds look like, full
// contractions and releases between neighbouring keyframes (the first failure the uniform
// draws missed, an iteration limit at a Puppy step, came from such a sample).
#include <chrono>
#include <cstdio>
#include <algorithm>
#include <map>
#include <mutex>
#include <thread>
#include <vector>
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

bool robustness_on(const std::string& path, int count, unsigned seed, int workers, bool extremes) {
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
  // the trajectories are drawn in order first, so the set does not depend on the number of workers
  std::mt19937 rng(seed);
  std::vector<GaitTiming> timings(count);
  std::vector<Eigen::VectorXd> zs(count);
  for (int i = 0; i < count; ++i) {
    timings[i].keyframes = (i % 2 == 0) ? 4 : 8;
    const ControlParameterization param(**model, timings[i], false);
    const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();
    zs[i].resize(param.num_parameters());
    for (int p = 0; p < zs[i].size(); ++p) {
      zs[i][p] = std::uniform_real_distribution<double>(lo[p], hi[p])(rng);
      if (extremes) {
        const double pick = std::uniform_real_distribution<double>(0, 1)(rng);
        if (pick < 0.25) zs[i][p] = lo[p];
        else if (pick < 0.5) zs[i][p] = hi[p];
      }
    }
  }
  int failures = 0;
  long steps = 0, iterations = 0, factorizations = 0;
  int max_iterations = 0, done = 0;
  const int progress_every = std::max(1, count / 20);  // long runs print as they go: a stopped run still tells
  std::map<std::string, int> causes;
  std::mutex mu;
  const auto t0 = Clock::now();
  auto work = [&](int worker, int workers) {
    Simulator sim(*model);
    for (int i = worker; i < count; i += workers) {
      const ControlParameterization param(**model, timings[i], false);
      sim.reset_warm_start();
      const Trajectory tr = rollout(sim, rest.x, rest.x, param.controls(zs[i]));
      std::lock_guard<std::mutex> lock(mu);
      for (const StepReport& r : tr.reports) {
        ++steps;
        iterations += r.iterations;
        factorizations += r.factorizations;
        max_iterations = std::max(max_iterations, r.iterations);
      }
      if (!tr.ok()) {
        ++failures;
        const StepReport& r = tr.reports.back();
        ++causes[to_string(r.status)];
        std::printf("  trajectory %d fails at step %d: %s (residual %.3g)\n", i, tr.steps(), to_string(r.status), r.residual);
      }
      if (++done % progress_every == 0 && done < count) {
        std::printf("    %d of %d done, %d failures, %.0f s\n", done, count, failures, since(t0));
        std::fflush(stdout);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w, workers);
  work(0, workers);
  for (auto& t : pool) t.join();
  const double s = since(t0);
  std::printf("  %-12s %-8s %5d trajectories  %4d failures  %6.2f Newton it/step  %5.2f factorizations/step  "
              "max %d it/step  %ld steps  %.1f s on %d workers\n",
              spec->name.c_str(), extremes ? "extremes" : "uniform", count, failures, steps ? double(iterations) / steps : 0.0,
              steps ? double(factorizations) / steps : 0.0, max_iterations, steps, s, workers);
  for (const auto& [cause, n] : causes) std::printf("    %d x %s\n", n, cause.c_str());
  return failures == 0;
}

}  // namespace

bool run_robustness_bench(const std::string& robots_dir, int count, const std::string& only, const std::string& draws) {
  std::printf("\nF) Random smooth in-bounds controls (gait parameterization; keyframes uniform in bounds, then\n"
              "   'extremes': each at its lower or upper bound with probability 1/4 each)\n");
  // one rollout per worker at a time; every rollout starts from an exact Hessian
  const int workers = 2;
  bool ok = true;
  for (bool extremes : {false, true}) {
    if (!draws.empty() && draws != (extremes ? "extremes" : "uniform")) continue;
    const unsigned shift = extremes ? 100 : 0;  // the uniform draws are the earlier passes' own
    if (only.empty() || only == "tripod")
      ok = robustness_on(robots_dir + "/tripod.json", count, 1 + shift, workers, extremes) && ok;
    if (only.empty() || only == "puppy")
      ok = robustness_on(robots_dir + "/puppy.json", count, 2 + shift, workers, extremes) && ok;
    if (only.empty() || only == "puppy_fine")
      ok = robustness_on(robots_dir + "/puppy_fine.json", std::max(1, count / 10), 3 + shift, workers, extremes) && ok;
  }
  return ok;
}

}  // namespace sinew::bench
