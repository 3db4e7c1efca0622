#include "sim/simulator.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "sim/step_jacobian.hpp"

namespace sinew {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void zero_pinned(const Model& m, Eigen::VectorXd& v) {
  if (m.pinned.empty()) return;
  for (int d = 0; d < v.size(); ++d)
    if (m.pinned[d]) v[d] = 0;
}

// adds a solve's counts and times to a step's, and takes its outcome
void add_solve(StepReport& total, const StepReport& r) {
  total.iterations += r.iterations;
  total.factorizations += r.factorizations;
  total.line_search_halvings += r.line_search_halvings;
  total.projected = total.projected || r.projected;
  total.factorization_seconds += r.factorization_seconds;
  total.converged_factorization = r.converged_factorization;
  total.residual = r.residual;
  total.energy = r.energy;
  total.status = r.status;
}

}  // namespace

const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::kConverged: return "converged";
    case StepStatus::kIterationLimit: return "iteration limit";
    case StepStatus::kLineSearchFailed: return "line search failed";
    case StepStatus::kNonFinite: return "non-finite";
    case StepStatus::kNotPositiveDefinite: return "not positive definite";
    case StepStatus::kCancelled: return "cancelled";
  }
  return "unknown";
}

Simulator::Simulator(std::shared_ptr<const Model> model)
    : model_(std::move(model)), hessian_(model_->pattern.get()) {
  cholesky_ = std::make_unique<SparseCholesky>(*model_->pattern);
  options_.max_iterations = model_->max_newton_iterations;
  options_.tolerance = model_->newton_tolerance;
  const double w = model_->total_mass() * model_->gravity.norm();
  weight_scale_ = w > 0 ? w : 1.0;
  double volume = 0;
  for (double v : model_->rest_volume) volume += v;
  elastic_round_off_ = 1e3 * std::numeric_limits<double>::epsilon() * std::abs(model_->mu) * volume;
}

double Simulator::residual(const Eigen::VectorXd& g) const {
  double r = 0;
  for (int i = 0; i < model_->num_nodes(); ++i) {
    Eigen::Vector3d gi = g.segment<3>(3 * i);
    for (int a = 0; a < 3; ++a)
      if (model_->is_pinned(3 * i + a)) gi[a] = 0;
    r = std::max(r, gi.norm());
  }
  return r / weight_scale_;
}

StepReport Simulator::step(const Eigen::VectorXd& x_prev, const Eigen::VectorXd& x_prev2,
                           const Eigen::VectorXd& controls, Eigen::VectorXd& x, ControlMode mode) {
  StepProblem p;
  p.model = model_.get();
  p.x_prev = &x_prev;
  p.x_prev2 = &x_prev2;
  p.motor_controls = controls;
  p.mode = mode;
  // initial guess: the cheapest (lowest Phi) of the inertial prediction
  // 2x^{k-1} - x^{k-2} + h^2 g (exact in free flight), the constant-velocity
  // extrapolation, and the previous state (best for bodies resting on the ground)
  const Model& m = *model_;
  const double h2 = m.time_step * m.time_step;
  Eigen::VectorXd candidates[3];
  candidates[1] = 2 * x_prev - x_prev2;
  candidates[0] = candidates[1];
  for (int i = 0; i < m.num_nodes(); ++i) candidates[0].segment<3>(3 * i) += h2 * m.gravity;
  candidates[2] = x_prev;
  double best = std::numeric_limits<double>::infinity();
  int pick = 2;
  for (int c = 0; c < 3; ++c) {
    if (!m.pinned.empty())
      for (int d = 0; d < x_prev.size(); ++d)
        if (m.pinned[d]) candidates[c][d] = x_prev[d];
    const double e = p.evaluate(candidates[c], nullptr, nullptr);
    if (e < best) {
      best = e;
      pick = c;
    }
  }
  x = std::move(candidates[pick]);
  if (p.implicit_load()) return implicit_load_step(p, x);
  return minimize(p, x);
}

StepReport Simulator::implicit_load_step(StepProblem p, Eigen::VectorXd& x) {
  const Eigen::VectorXd guess = x;
  StepReport rep = implicit_load_solve(p, x);
  if (succeeded(rep.status) || rep.status == StepStatus::kCancelled || !(model_->coulomb_slip > 0)) return rep;
  // a hard step (feet that switch between sticking and sliding in a stick zone a fraction of a
  // micrometre wide): continuation in the slip width, from a thousand times it down to it, each
  // stage started from the last stage's solution
  StepReport total = rep;
  x = guess;
  for (double scale : {1000.0, 100.0, 10.0, 1.0}) {
    p.slip_scale = scale;
    const StepReport r = implicit_load_solve(p, x);
    add_solve(total, r);
    total.load_passes += r.load_passes;
    total.seconds += r.seconds;
    if (!succeeded(r.status)) break;
  }
  return total;
}

StepReport Simulator::implicit_load_solve(StepProblem p, Eigen::VectorXd& x) {
  const auto t0 = Clock::now();
  const Model& m = *model_;
  Eigen::VectorXd load = x;  // the initial guess's normal forces first
  p.friction_load = &load;
  StepReport total;
  Eigen::VectorXd g(x.size());
  for (int pass = 0;; ++pass) {
    const StepReport r = minimize(p, x);
    add_solve(total, r);
    total.load_passes = pass + 1;
    // a solve that needed no iteration: x solves the step with its own load
    if (!succeeded(r.status) || (pass > 0 && r.iterations == 0)) break;
    if (pass + 1 >= options_.max_load_passes) {
      total.status = StepStatus::kIterationLimit;
      break;
    }
    // the next load: a Newton step on the step's own equation grad Phi(x; N(x)) = 0, whose
    // Jacobian is the Hessian plus the load's columns (sim/step_jacobian.hpp), with the
    // factor the solve ended with. Moving the load to x alone (IPC's lagged iterations)
    // converges linearly, at the rate the load feeds back into the body's pitch, and not at
    // all where that is above one (a tall body on high friction).
    load = x;
    if (factor_valid_) {
      g.setZero();
      p.evaluate(x, &g, nullptr);
      zero_pinned(m, g);
      const NodeBlocks d_load = load_derivative(p, x);
      Eigen::VectorXd dx = StepJacobian(m, *cholesky_, d_load).solve(Eigen::MatrixXd(-g));
      zero_pinned(m, dx);
      if (dx.allFinite()) {
        // the predicted solution, if its own equation's residual is smaller (near a switch
        // between sticking and sliding the linearization can overshoot); the solve then
        // starts there too
        Eigen::VectorXd predicted = x + dx, g_predicted = Eigen::VectorXd::Zero(x.size());
        StepProblem q = p;
        q.friction_load = &predicted;
        if (std::isfinite(q.evaluate(predicted, &g_predicted, nullptr)) && g_predicted.allFinite()) {
          zero_pinned(m, g_predicted);
          if (residual(g_predicted) < residual(g)) {
            load = predicted;
            x = std::move(predicted);
          }
        }
      }
    }
  }
  total.seconds = seconds_since(t0);
  return total;
}

StepReport Simulator::solve_static(const Eigen::VectorXd& controls, Eigen::VectorXd& x,
                                   const Eigen::VectorXd* friction_anchor, ControlMode mode) {
  StepProblem p;
  p.model = model_.get();
  p.friction_anchor = friction_anchor;
  p.motor_controls = controls;
  p.mode = mode;
  return minimize(p, x);
}

StepReport Simulator::minimize(const StepProblem& p, Eigen::VectorXd& x) {
  const auto t0 = Clock::now();
  const Model& m = *model_;
  StepReport rep;
  auto finish = [&](StepStatus s) {
    if (s == StepStatus::kConverged && options_.factorize_at_convergence) {
      const auto tf = Clock::now();
      hessian_.set_zero();
      p.evaluate(x, nullptr, &hessian_, false);
      factor_valid_ = cholesky_->factorize(hessian_, m.pinned);
      rep.converged_factorization = factor_valid_;
      rep.factorization_seconds += seconds_since(tf);
    }
    rep.status = s;
    rep.seconds = seconds_since(t0);
    return rep;
  };
  if (!p.motor_controls.allFinite() || !x.allFinite()) return finish(StepStatus::kNonFinite);

  Eigen::VectorXd g(x.size()), g_trial(x.size()), x_trial(x.size());
  g.setZero();
  double magnitude = 0;
  double energy = p.evaluate(x, &g, nullptr, false, &magnitude);
  if (!std::isfinite(energy) || !g.allFinite()) return finish(StepStatus::kNonFinite);
  zero_pinned(m, g);
  rep.energy = energy;
  rep.residual = residual(g);

  // moves to the trial point whose energy, gradient and residual were evaluated
  auto take_trial = [&](double e_trial, double r_trial) {
    x.swap(x_trial);
    g.swap(g_trial);
    energy = e_trial;
    rep.energy = energy;
    rep.residual = r_trial;
  };
  Eigen::VectorXd dx(x.size());
  // max_iterations caps the (expensive) factorizations while Newton struggles; past it, a
  // solve goes on (to four times the cap) as long as it still makes progress: an iteration
  // that lowers the energy by the line search's sufficient decrease (every damped step, and
  // every full step away from the floating-point floor), or that cuts the residual by a
  // tenth (a full step at the floor, where the energy no longer resolves the decrease). A
  // step that crosses a contact or a cable going taut can spend thirty damped iterations
  // finding the basin and then converge (Puppy steps converged at 32, 35 and 48
  // factorizations, tests/engine/sim/random_controls_test.cpp), and stopping it there loses
  // a state that was a few iterations away. What still stops at the cap is a solve stalled
  // at round-off. Cheap iterations that reuse a factorization are capped at four times the
  // factorizations.
  const int hard_cap = 4 * options_.max_iterations;
  // an energy change this small is round-off: the floating-point floor. It is a fraction of
  // the terms' absolute values (they cancel: a body near the origin of gravity's potential has
  // a net Phi far below their round-off), and at least a thousand times the elastic energy's
  // own round-off: near F = I a tet's neo-Hookean energy is a difference of O(mu) terms, so it
  // carries mu V eps whatever its value.
  const double energy_floor = 1e-11 * std::max(magnitude, std::abs(energy)) + elastic_round_off_;
  bool progressing = true;  // the last factorized iteration lowered the energy or cut the residual by a tenth
  for (int it = 0; (rep.factorizations < options_.max_iterations || (progressing && rep.factorizations < hard_cap)) &&
                   it < 5 * hard_cap;
       ++it) {
    if (rep.residual <= options_.tolerance) return finish(StepStatus::kConverged);
    if (options_.cancel && options_.cancel->load(std::memory_order_relaxed)) return finish(StepStatus::kCancelled);

    // a cheap step first: the factorization kept from the previous iteration or
    // time step (the Hessian at a nearby state) as a preconditioner. It is taken
    // only if it decreases the energy and at least halves the residual; otherwise
    // the exact Hessian is factorized here.
    if (options_.reuse_factorization && factor_valid_ && it - rep.factorizations < 4 * options_.max_iterations) {
      dx = -cholesky_->solve(g);
      zero_pinned(m, dx);
      const double slope = g.dot(dx);
      if (dx.allFinite() && slope < 0) {
        x_trial = x + dx;
        g_trial.setZero();
        const double e_trial = p.evaluate(x_trial, &g_trial, nullptr);
        if (std::isfinite(e_trial) && g_trial.allFinite()) {
          zero_pinned(m, g_trial);
          const double r_trial = residual(g_trial);
          const bool decrease = e_trial <= energy + options_.armijo * slope ||
                                std::abs(e_trial - energy) <= energy_floor;
          if (decrease && r_trial <= 0.5 * rep.residual) {
            ++rep.iterations;
            take_trial(e_trial, r_trial);
            continue;
          }
        }
      }
    }

    // Newton direction: exact Hessian first; if it is indefinite, project each
    // element's tangent to PSD; as a last resort add a growing diagonal shift
    const auto tf = Clock::now();
    hessian_.set_zero();
    p.evaluate(x, nullptr, &hessian_, false);
    bool ok = cholesky_->factorize(hessian_, m.pinned);
    if (!ok) {
      rep.projected = true;
      hessian_.set_zero();
      p.evaluate(x, nullptr, &hessian_, true);
      ok = cholesky_->factorize(hessian_, m.pinned);
      double shift = 1e-8 * (hessian_.values().empty() ? 1.0 : std::abs(hessian_.values()[0]) + 1.0);
      for (int attempt = 0; !ok && attempt < 20; ++attempt, shift *= 10) {
        BlockMatrix shifted = hessian_;
        for (int i = 0; i < m.num_nodes(); ++i) shifted.add(i, i, shift * Eigen::Matrix3d::Identity());
        ok = cholesky_->factorize(shifted, m.pinned);
      }
    }
    factor_valid_ = ok;
    rep.factorization_seconds += seconds_since(tf);
    ++rep.iterations;
    ++rep.factorizations;
    if (!ok) return finish(StepStatus::kNotPositiveDefinite);
    dx = -cholesky_->solve(g);
    zero_pinned(m, dx);
    if (!dx.allFinite()) return finish(StepStatus::kNonFinite);
    const double slope = g.dot(dx);
    const double residual_before = rep.residual, energy_before = energy;
    // progress, judged once this iteration has moved x: the energy fell beyond round-off, or
    // (at the floor) the residual fell by a tenth
    auto made_progress = [&] {
      return energy_before - energy > energy_floor || rep.residual <= 0.9 * residual_before;
    };

    // the full Newton step first, with its gradient (reused when accepted)
    x_trial = x + dx;
    g_trial.setZero();
    double e_trial = p.evaluate(x_trial, &g_trial, nullptr);
    bool accepted = false;
    if (std::isfinite(e_trial) && g_trial.allFinite()) {
      zero_pinned(m, g_trial);
      const double r_trial = residual(g_trial);
      const bool decrease = e_trial <= energy + options_.armijo * slope;
      // at the floating-point floor the energy no longer resolves the decrease
      // (its change is roundoff); Newton's step is then judged by the residual
      const bool at_floor = std::abs(e_trial - energy) <= energy_floor;
      if (decrease || (at_floor && r_trial < rep.residual)) {
        take_trial(e_trial, r_trial);
        progressing = made_progress();
        continue;
      }
    }
    // backtracking: accept only finite energy (no inverted tet) with sufficient decrease
    double alpha = 0.5;
    for (int k = 1; k <= options_.max_halvings; ++k, alpha *= 0.5) {
      ++rep.line_search_halvings;
      x_trial = x + alpha * dx;
      e_trial = p.evaluate(x_trial, nullptr, nullptr);
      if (std::isfinite(e_trial) && e_trial <= energy + options_.armijo * alpha * slope) {
        accepted = true;
        break;
      }
    }
    if (!accepted) return finish(StepStatus::kLineSearchFailed);
    x.swap(x_trial);
    g.setZero();
    energy = p.evaluate(x, &g, nullptr);
    if (!std::isfinite(energy) || !g.allFinite()) return finish(StepStatus::kNonFinite);
    zero_pinned(m, g);
    rep.energy = energy;
    rep.residual = residual(g);
    progressing = made_progress();
  }
  if (rep.residual <= options_.tolerance) return finish(StepStatus::kConverged);
  return finish(StepStatus::kIterationLimit);
}

}  // namespace sinew
