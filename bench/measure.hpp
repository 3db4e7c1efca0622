#pragma once
// Measurements behind sinew_bench: kernel timings (CHOLMOD factorization and
// solves, energy/gradient/Hessian evaluation) at one state, and timed rollouts.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/model.hpp"
#include "sim/rollout.hpp"
#include "sim/simulator.hpp"

namespace sinew::bench {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v);

// how many times to repeat a kernel: at least min_reps, more while the budget lasts
struct RepeatPolicy {
  int min_reps = 10;
  int max_reps = 100;
  double budget_seconds = 2.0;  // per kernel
};

// medians [ms] of the kernels one Newton iteration runs, on the dynamic step
// problem with x_prev = x_prev2 = x and zero controls
struct KernelTimes {
  bool factor_ok = false;        // the exact Hessian at x was positive definite
  bool projected = false;        // ... or not, and the PSD-projected one was used instead
  int factor_reps = 0;
  double analyze_ms = 0;         // symbolic analysis (once per mesh, for reference)
  double factor_ms = 0;          // numeric factorization only
  double solve1_ms = 0;          // one right-hand side
  double solve32_ms = 0;         // 32 right-hand sides at once
  double energy_ms = 0;          // Phi only (line search, initial-guess choice)
  double gradient_ms = 0;        // Phi + gradient
  double hessian_ms = 0;         // Phi + Hessian assembly (set_zero included)
  long factor_nonzeros = 0;
};
KernelTimes measure_kernels(const Model& model, const Eigen::VectorXd& x, const RepeatPolicy& policy);

struct RolloutFigures {
  int steps = 0;                 // steps taken
  int converged = 0;             // of which converged
  double seconds = 0;            // wall time of the whole rollout
  double newton_mean = 0;        // Newton iterations per step
  double factorizations_mean = 0;  // numeric factorizations per step (iterations reusing one need none)
  double converged_factorizations_mean = 0;  // of which at the converged state (NewtonOptions::factorize_at_convergence)
  double ms_per_step = 0;        // mean wall time of a step
  double halvings_mean = 0;      // line-search halvings per step
  int projected_steps = 0;       // steps that needed the PSD projection
  int zero_iteration_steps = 0;  // steps whose initial guess already met the tolerance
  int max_iterations = 0;        // most Newton iterations any step took
  double assembly_factor_seconds = 0;  // sum of StepReport::factorization_seconds (assembly + factorization)
  std::string first_failure;     // "step k: status" of the first non-converged step, empty if none
  Eigen::VectorXd final_state;
};
// a timed rollout from (x0, x_prev) that keeps going after a failed step; the trajectory
// goes to *out when given
RolloutFigures timed_rollout(Simulator& sim, const Eigen::VectorXd& x0, const Eigen::VectorXd& x_prev,
                             const Eigen::MatrixXd& controls, Trajectory* out = nullptr);

// the benchmark's control trajectory: u_m(t) = A_m (0.5 - 0.5 cos(2 pi t / T + 2 pi m / M)),
// A_m = 0.5 max_contraction_m, t = 0 .. steps-1 (row t drives step t+1)
Eigen::MatrixXd cyclic_controls(const Model& model, int steps, int period);

// where the rollout's time goes, estimated from kernel timings and the rollout's counts [s]
struct TimeBreakdown {
  double assembly = 0, factorization = 0, solves = 0, evaluations = 0, other = 0;
};
TimeBreakdown estimate_breakdown(const KernelTimes& k, const RolloutFigures& r);

}  // namespace sinew::bench
