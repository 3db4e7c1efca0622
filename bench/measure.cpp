#include "measure.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "model/block_pattern.hpp"
#include "sim/cholesky.hpp"
#include "sim/step_problem.hpp"

namespace sinew::bench {
namespace {

// repeats f per the policy and returns the median wall time [ms]
double time_median_ms(const RepeatPolicy& policy, const std::function<void()>& f, int* reps_out = nullptr) {
  std::vector<double> ms;
  const auto start = Clock::now();
  while (static_cast<int>(ms.size()) < policy.max_reps &&
         (static_cast<int>(ms.size()) < policy.min_reps || seconds_since(start) < policy.budget_seconds)) {
    const auto t0 = Clock::now();
    f();
    ms.push_back(1e3 * seconds_since(t0));
  }
  if (reps_out) *reps_out = static_cast<int>(ms.size());
  return median(ms);
}

// keeps the optimizer from discarding results whose value is never used
volatile double g_sink = 0;

}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t n = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + n, v.end());
  double m = v[n];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + n));
  return m;
}

KernelTimes measure_kernels(const Model& model, const Eigen::VectorXd& x, const RepeatPolicy& policy) {
  KernelTimes k;
  StepProblem p;
  p.model = &model;
  p.x_prev = &x;
  p.x_prev2 = &x;
  p.motor_controls = Eigen::VectorXd::Zero(model.num_motors());

  const auto ta = Clock::now();
  SparseCholesky chol(*model.pattern);
  k.analyze_ms = 1e3 * seconds_since(ta);

  BlockMatrix H(model.pattern.get());
  p.evaluate(x, nullptr, &H, false);
  k.factor_ok = chol.factorize(H, model.pinned);
  if (!k.factor_ok) {
    k.projected = true;
    H.set_zero();
    p.evaluate(x, nullptr, &H, true);
    if (!chol.factorize(H, model.pinned)) return k;  // nothing to time
  }
  k.factor_nonzeros = chol.factor_nonzeros();
  k.factor_ms = time_median_ms(policy, [&] { chol.factorize(H, model.pinned); }, &k.factor_reps);

  const int n = model.num_dofs();
  const Eigen::VectorXd b1 = Eigen::VectorXd::Random(n);
  const Eigen::MatrixXd b32 = Eigen::MatrixXd::Random(n, 32);
  k.solve1_ms = time_median_ms(policy, [&] { g_sink = g_sink + chol.solve(b1)[0]; });
  k.solve32_ms = time_median_ms(policy, [&] { g_sink = g_sink + chol.solve(b32)(0, 0); });

  Eigen::VectorXd g(n);
  k.energy_ms = time_median_ms(policy, [&] { g_sink = g_sink + p.evaluate(x, nullptr, nullptr); });
  k.gradient_ms = time_median_ms(policy, [&] {
    g.setZero();
    g_sink = g_sink + p.evaluate(x, &g, nullptr);
  });
  k.hessian_ms = time_median_ms(policy, [&] {
    H.set_zero();
    g_sink = g_sink + p.evaluate(x, nullptr, &H, k.projected);
  });
  return k;
}

RolloutFigures timed_rollout(Simulator& sim, const Eigen::VectorXd& x0, const Eigen::VectorXd& x_prev,
                             const Eigen::MatrixXd& controls, Trajectory* out) {
  RolloutOptions opt;
  opt.stop_on_failure = false;
  const auto t0 = Clock::now();
  Trajectory tr = rollout(sim, x0, x_prev, controls, opt);
  RolloutFigures f;
  f.seconds = seconds_since(t0);
  f.steps = tr.steps();
  long iterations = 0, halvings = 0, factorizations = 0, converged_factorizations = 0;
  double step_seconds = 0;
  for (int k = 0; k < f.steps; ++k) {
    const StepReport& r = tr.reports[k];
    if (succeeded(r.status)) ++f.converged;
    else if (f.first_failure.empty())
      f.first_failure = "step " + std::to_string(k + 1) + ": " + to_string(r.status) + " (residual " +
                        std::to_string(r.residual) + ")";
    iterations += r.iterations;
    factorizations += r.factorizations;
    converged_factorizations += r.converged_factorization ? 1 : 0;
    halvings += r.line_search_halvings;
    step_seconds += r.seconds;
    f.assembly_factor_seconds += r.factorization_seconds;
    if (r.projected) ++f.projected_steps;
    if (r.iterations == 0) ++f.zero_iteration_steps;
    f.max_iterations = std::max(f.max_iterations, r.iterations);
  }
  if (f.steps > 0) {
    f.newton_mean = static_cast<double>(iterations) / f.steps;
    f.factorizations_mean = static_cast<double>(factorizations) / f.steps;
    f.converged_factorizations_mean = static_cast<double>(converged_factorizations) / f.steps;
    f.halvings_mean = static_cast<double>(halvings) / f.steps;
    f.ms_per_step = 1e3 * step_seconds / f.steps;
  }
  f.final_state = tr.states.back();
  if (out) *out = std::move(tr);
  return f;
}

Eigen::MatrixXd cyclic_controls(const Model& model, int steps, int period) {
  const int M = model.num_motors();
  Eigen::MatrixXd u(steps, M);
  for (int t = 0; t < steps; ++t)
    for (int m = 0; m < M; ++m) {
      const double A = 0.5 * model.motors[m].max_contraction;
      const double phase = 2 * M_PI * m / M;
      u(t, m) = A * (0.5 - 0.5 * std::cos(2 * M_PI * t / period + phase));
    }
  return u;
}

TimeBreakdown estimate_breakdown(const KernelTimes& k, const RolloutFigures& r) {
  TimeBreakdown b;
  const double its = r.newton_mean * r.steps;
  const double facts = r.factorizations_mean * r.steps;
  const double halvings = r.halvings_mean * r.steps;
  b.assembly = 1e-3 * facts * k.hessian_ms;
  b.factorization = 1e-3 * facts * k.factor_ms;
  b.solves = 1e-3 * its * k.solve1_ms;
  // per step: 3 energies for the initial guess + 1 gradient; per iteration one trial
  // gradient; per halving one energy
  b.evaluations = 1e-3 * (r.steps * (3 * k.energy_ms + k.gradient_ms) + its * k.gradient_ms + halvings * k.energy_ms);
  b.other = r.seconds - b.assembly - b.factorization - b.solves - b.evaluations;
  return b;
}

}  // namespace sinew::bench
