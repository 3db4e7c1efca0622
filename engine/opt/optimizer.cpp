// One file, read whole: the Gauss-Newton iteration, its trial batch, the L-BFGS hand-over and
// the continuation share the loop state (the best z, its trajectory, the stop rule); split, each
// piece would take the whole of it as arguments.
#include "opt/optimizer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <Eigen/Dense>

#include "opt/lbfgs.hpp"
#include "sim/rollout_pool.hpp"
#include "sim/stand_check.hpp"

namespace sinew {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Levenberg-Marquardt dampings tried at once (one rollout worker each); fixed, so that the
// result does not depend on the number of threads
constexpr int kTrialBatch = 2;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

const char* to_string(OptimizerStop r) {
  switch (r) {
    case OptimizerStop::kIterationLimit: return "iteration limit";
    case OptimizerStop::kConverged: return "converged (relative decrease below tolerance)";
    case OptimizerStop::kStationary: return "stationary (projected gradient is zero)";
    case OptimizerStop::kNoDecrease: return "no decrease found along the step direction (converged or stuck)";
    case OptimizerStop::kTrialsFailed: return "no decrease found";
    case OptimizerStop::kDerivativesFailed: return "derivatives failed";
    case OptimizerStop::kCancelled: return "cancelled";
  }
  return "unknown";
}

std::string OptimizationResult::stop_message() const {
  return stop_detail.empty() ? std::string(to_string(stop)) : std::string(to_string(stop)) + ": " + stop_detail;
}

double yaw_angle(const Model& m, const Eigen::VectorXd& x) { return -heading_angle(m, x); }

double speed_body_lengths_per_minute(const Model& m, const Trajectory& tr, const GaitTiming& t,
                                     const TargetPath* target) {
  return speed_over_cycles(m, tr, t, 1, 2, target);
}

Eigen::MatrixXd repeat_cycles(const Eigen::MatrixXd& u, const GaitTiming& t, int cycles) {
  Eigen::MatrixXd out(t.prep_steps + cycles * t.cycle_steps, u.cols());
  out.topRows(t.prep_steps) = u.topRows(t.prep_steps);
  for (int c = 0; c < cycles; ++c)
    out.middleRows(t.prep_steps + c * t.cycle_steps, t.cycle_steps) =
        u.middleRows(t.prep_steps + std::min(c, 1) * t.cycle_steps, t.cycle_steps);
  return out;
}

double speed_over_cycles(const Model& m, const Trajectory& tr, const GaitTiming& t, int first, int last,
                         const TargetPath* target) {
  const int k0 = t.prep_steps + (first - 1) * t.cycle_steps, k1 = t.prep_steps + last * t.cycle_steps;
  if (first < 1 || last < first || tr.steps() < k1) return 0;
  const Eigen::Vector3d a = center_of_mass(m, tr.states[k0]), b = center_of_mass(m, tr.states[k1]);
  double dist = std::hypot(b.x() - a.x(), b.z() - a.z());
  if (target && target->kind == TargetPath::Kind::kLine) {
    const double h = target->heading_deg * M_PI / 180;
    dist = (b.x() - a.x()) * std::cos(h) + (b.z() - a.z()) * std::sin(h);
  }
  return dist / m.body_length / ((k1 - k0) * m.time_step) * 60.0;
}

double target_heading_change_deg(const TargetPath& t, const GaitTiming& timing, double time_step) {
  const double length = t.speed * 2 * timing.cycle_steps * time_step;  // walked over the two cycles
  switch (t.kind) {
    case TargetPath::Kind::kLine: return 0;
    case TargetPath::Kind::kArc: return (t.turn_left ? 1 : -1) * length / t.radius * 180 / M_PI;
    case TargetPath::Kind::kPolyline: {
      if (t.polyline.size() < 3) return 0;
      const Eigen::Vector2d a = t.polyline[1] - t.polyline[0], b = t.polyline.back() - t.polyline[t.polyline.size() - 2];
      // (x, z) with +z to the left: a left turn is positive
      return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)) * 180 / M_PI;
    }
  }
  return 0;
}

double heading_change_deg(const Model& m, const Trajectory& tr, const GaitTiming& t) {
  if (tr.steps() < t.total_steps()) return 0;
  // heading is about +y; a left turn (towards +z) is a positive change
  return -(yaw_angle(m, tr.states[t.total_steps()]) - yaw_angle(m, tr.states[0])) * 180.0 / M_PI;
}

std::string gait_verdict(const GaitVerdictInputs& in) {
  char buf[640];
  const double ratio = in.target_speed > 0 ? in.speed / in.target_speed : 0;
  std::string s;
  // a fall is said first: whatever the COM did, the robot ended up over
  if (in.max_tilt_deg > in.tilt_bound_deg) {
    std::snprintf(buf, sizeof buf, "falls over (it tilts up to %.0f degrees from upright, beyond the gait's %.0f): ",
                  in.max_tilt_deg, in.tilt_bound_deg);
    s = buf;
  }
  if (!in.optimized) {  // controls evaluated as given (no iterations, no discovery): what they do, no advice
    std::snprintf(buf, sizeof buf,
                  "these controls (evaluated, not optimized) move the robot %.1f mm/s along the target path, %.0f%% of "
                  "its %.1f mm/s",
                  in.speed * 1e3, 100 * ratio, in.target_speed * 1e3);
    s += buf;
  } else if (in.target_speed > 0 && ratio < 0.25) {
    std::snprintf(buf, sizeof buf,
                  "no gait found: the best controls move the robot %.1f mm/s along the target path against its %.1f "
                  "mm/s (%.0f%%).",
                  in.speed * 1e3, in.target_speed * 1e3, 100 * ratio);
    s += buf;
    if (in.discovery_evaluations > 0) {
      std::snprintf(buf, sizeof buf, " Gait discovery tried %d candidate controls; the best (%s) moved it %.1f mm/s.",
                    in.discovery_evaluations, in.discovery_origin.c_str(), in.discovery_speed * 1e3);
      s += buf;
    }
    s += " These motors may not be able to make this design walk: check that the cables bend legs that touch the "
         "ground, the motors' contraction bounds, and the material's stiffness against the robot's weight; another "
         "discovery seed may also help. A slower target does not: standing still is then already close to it.";
    return s;
  } else {
    std::snprintf(buf, sizeof buf, "walks at %.1f mm/s, %.0f%% of the target's %.1f mm/s", in.speed * 1e3, 100 * ratio,
                  in.target_speed * 1e3);
    s += buf;
    // how it moves, where that is not walking: a lunge that is not kept up, feet that never lift
    if (in.speed_cycles_12 > 0 && in.speed_cycles_34 < 0.25 * in.speed_cycles_12) {
      std::snprintf(buf, sizeof buf,
                    "; it lunges rather than walks: %.2f body lengths per minute over cycles 1-2, %.2f over cycles 3-4 "
                    "with the cycle played on",
                    in.speed_cycles_12, in.speed_cycles_34);
      s += buf;
    }
    if (in.foot_lift >= 0 && in.foot_lift < 1e-3) {
      std::snprintf(buf, sizeof buf, "; it slides: no foot lifts more than 1 mm (at most %.2f mm)", in.foot_lift * 1e3);
      s += buf;
    }
  }
  if (in.kept_discovery)
    s += "; Gauss-Newton's controls walked slower over cycles 3-4 than gait discovery's candidate, so discovery's "
         "were kept";
  else if (in.paced_by_discovery)
    s += "; the target was faster than gait discovery found this design can walk, so Gauss-Newton tracked the "
         "path's pace (a free COM offset) rather than its position";
  if (in.target_heading_change_deg != 0) {
    std::snprintf(buf, sizeof buf, "; turns %.0f of the target's %.0f degrees (%s)", in.heading_change_deg,
                  in.target_heading_change_deg,
                  std::abs(in.heading_change_deg - in.target_heading_change_deg) <= 15 ? "within 15" : "more than 15 off");
    s += buf;
  }
  return s;
}

Result<OptimizationProblem> make_problem(std::shared_ptr<const Model> model, const GaitSettings& gait,
                                         const std::atomic<bool>* cancel) {
  OptimizationProblem p;
  p.model = model;
  p.gait = gait;
  Simulator sim(model);
  sim.options().cancel = cancel;
  const SettleResult rest = settle(sim, model->rest_positions(), 400, 1e-4, cancel);
  if (rest.cancelled) return Error{ErrorCode::kCancelled, "cancelled while the robot settled"};
  // a body that squashed (its centre of mass down by 30% of its height), fell over or did not settle did not stand
  if (!stood_enough(classify_settling(*model, rest))) return Error::solver(settle_failure_message(*model, rest));
  p.rest_state = rest.x;
  p.settle_speed = rest.max_speed;
  p.settle_steps = rest.steps;
  if (rest.max_speed >= 1e-4) {
    char note[200];
    std::snprintf(note, sizeof note,
                  "the robot had not come to rest after %d settling steps: still creeping at %.2f mm/s (the paper's "
                  "viscous friction cannot hold it on a %.1f degree slope); the gait starts from that state",
                  rest.steps, rest.max_speed * 1e3, std::acos(std::max(-1.0, std::min(1.0, -model->gravity.y() / model->gravity.norm()))) * 180 / M_PI);
    p.settle_note = note;
  }
  p.targets = target_com(gait.target, center_of_mass(*model, rest.x), gait.timing, model->time_step);
  return p;
}

namespace {


// never less than discovery found: discovery's candidate played over four cycles; when it walks
// faster over cycles 3-4 than the result, the result becomes discovery's candidate (its objective
// on the gait's own terms), and why is said in stop_detail
template <class Simulate>
void keep_discovery_if_faster(OptimizationResult& res, Simulate&& simulate_controls, const OptimizationProblem& prob,
                              const ControlParameterization& param) {
  const Model& m = *prob.model;
  const GaitSettings& g = prob.gait;
  const Eigen::MatrixXd controls = param.controls(res.discovery->z);
  const Trajectory four = simulate_controls(repeat_cycles(controls, param.timing(), 4));
  if (!four.ok()) return;
  const double d12 = speed_over_cycles(m, four, param.timing(), 1, 2, &g.target);
  const double d34 = speed_over_cycles(m, four, param.timing(), 3, 4, &g.target);
  res.discovery_speed_cycles_34 = d34;
  if (!(d34 > res.speed_cycles_34 + 1e-9) || res.z == res.discovery->z) return;
  Trajectory tr = simulate_controls(controls);
  if (!tr.ok()) return;
  char note[240];
  std::snprintf(note, sizeof note,
                "Gauss-Newton's controls walked %.2f body lengths per minute over cycles 3-4, discovery's candidate %.2f: "
                "discovery's are kept",
                res.speed_cycles_34, d34);
  res.stop_detail = res.stop_detail.empty() ? note : res.stop_detail + "; " + note;
  res.z = res.discovery->z;
  res.objective = evaluate_objective(m, tr, prob.targets, g);
  res.controls = controls;
  res.controls_post = g.mode == ControlMode::kContraction ? zero_slack_controls(m, controls, tr.states) : controls;
  res.trajectory = std::move(tr);
  res.speed_cycles_12 = d12;
  res.speed_cycles_34 = d34;
  res.kept_discovery = true;
}

// the local method (after discovery, if asked) on the problem's own targets; `last_stage`
// false skips what only the final result needs (the four-cycle rollout)
Result<OptimizationResult> optimize_targets(const OptimizationProblem& prob, const ControlParameterization& param,
                                            const Eigen::VectorXd& z0, const OptimizerOptions& opt, bool last_stage) {
  const auto t_start = Clock::now();
  const Model& m = *prob.model;
  const GaitSettings& g = prob.gait;
  const int P = param.num_parameters();
  if (z0.size() != P) return Error::invalid("initial parameters: expected " + std::to_string(P) + " values");
  if (!z0.allFinite()) return Error::invalid("initial parameters are not finite");
  const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();

  // one simulator per trial worker; every rollout starts from an exact Hessian
  // (reset_warm_start), so a rollout depends only on its controls, not on which worker ran
  // it or what that worker solved before
  RolloutPool sims(prob.model, std::min(opt.sensitivity_threads, kTrialBatch), opt.cancel);
  std::mutex time_mutex;
  double rollout_time = 0;
  int rollouts = 0;
  auto simulate_on = [&](Simulator& sim, const Eigen::MatrixXd& controls) {
    const auto t0 = Clock::now();
    // a cancel request ends the rollout within one time step (it then counts as failed)
    RolloutOptions ro;
    if (opt.cancel) ro.on_step = [&](int, const StepReport&) { return !opt.cancel->load(); };
    sim.reset_warm_start();
    Trajectory tr = rollout(sim, prob.rest_state, prob.rest_state, controls, ro, g.mode);
    std::lock_guard<std::mutex> lock(time_mutex);
    rollout_time += since(t0);
    ++rollouts;
    return tr;
  };
  auto simulate_controls = [&](const Eigen::MatrixXd& controls) { return simulate_on(sims.simulator(0), controls); };
  auto simulate = [&](const Eigen::VectorXd& z) { return simulate_controls(param.controls(z)); };
  // rollouts of several parameter vectors at once, one worker each
  auto simulate_batch = [&](const std::vector<Eigen::VectorXd>& zs) {
    std::vector<Trajectory> out(zs.size());
    sims.run(static_cast<int>(zs.size()), [&](Simulator& sim, int i) {
      try {
        out[i] = simulate_on(sim, param.controls(zs[i]));
      } catch (const std::exception&) {  // an allocation failure is this trial's failure
        out[i] = Trajectory{};
      }
    });
    return out;
  };
  auto cancelled = [&] { return opt.cancel && opt.cancel->load(); };

  OptimizationResult res;
  res.z = z0.cwiseMax(lo).cwiseMin(hi);
  if (opt.discover) {
    DiscoveryOptions dopt = opt.discovery;
    dopt.cancel = opt.cancel;
    auto found = discover_gait(prob, param, res.z, dopt, opt.on_discovery);
    if (!found) return found.error();
    res.discovery = *found;
    res.z = found->z;
    if (found->cancelled) return Error{ErrorCode::kCancelled, "optimization cancelled during gait discovery"};
    // against a target it cannot keep up with, the fixed-offset COM term is nearly as low
    // standing near the start as walking slowly, and Gauss-Newton handed discovery's walk back
    // (a quadruped: 1.16 BL/min found, 0.49 kept); with a free offset it asks for the path's
    // pace (discovery's own ranking). The user's target is kept where discovery came near it.
    const double found_speed = found->speed * m.body_length / 60;  // [m/s]
    if (opt.keep_discovery_floor && !g.com_offset_free && g.target.speed > 0 && found_speed < kPacedBelow * g.target.speed) {
      OptimizationProblem paced = prob;
      paced.gait.com_offset_free = true;
      OptimizerOptions o = opt;
      o.discover = false;
      auto r = optimize_targets(paced, param, found->z, o, last_stage);
      if (!r) return r;
      r->discovery = *found;
      r->paced_by_discovery = true;
      r->objective = evaluate_objective(m, r->trajectory, prob.targets, g);  // on the gait's own objective
      if (last_stage && !cancelled()) keep_discovery_if_faster(*r, simulate_controls, prob, param);
      r->total_seconds = since(t_start);
      return r;
    }
  }
  res.trajectory = simulate(res.z);
  if (res.trajectory.cancelled) return Error{ErrorCode::kCancelled, "optimization cancelled before its first rollout finished"};
  if (!res.trajectory.ok())
    return Error::solver("the initial controls do not simulate (" + std::string(to_string(res.trajectory.reports.back().status)) +
                         " at step " + std::to_string(res.trajectory.steps()) + "); start from smaller contractions");
  res.objective = evaluate_objective(m, res.trajectory, prob.targets, g);
  {
    IterationReport r0;
    r0.objective = res.objective.total;
    r0.com = res.objective.com;
    r0.terms = res.objective.terms;
    r0.slack = res.objective.slack;
    r0.rollout_seconds = rollout_time;
    r0.seconds = since(t_start);
    r0.accepted = true;
    res.iterations.push_back(r0);
    if (opt.on_iteration) opt.on_iteration(r0, res.z, res.trajectory);
  }

  double lambda = -1;  // Levenberg-Marquardt damping, set from the first Hessian
  // L-BFGS memory
  LbfgsMemory memory;
  Eigen::VectorXd z_prev, grad_prev;
  bool have_prev = false;
  double sens_time = 0, iter_time = 0;
  int iters_done = 0;
  res.stop = OptimizerStop::kIterationLimit;
  bool lbfgs = opt.method == OptimizerMethod::kLbfgs;  // Gauss-Newton hands over when it crawls
  for (int it = 1; it <= opt.max_iterations; ++it) {
    if (cancelled()) {
      res.stop = OptimizerStop::kCancelled;
      break;
    }
    const auto t_it = Clock::now();
    IterationReport rep;
    rep.iteration = it;
    rep.quasi_newton = lbfgs;
    bool accepted = false;
    // a trial that diverged is never accepted (its objective is +inf); count it and keep why
    std::string last_failure;
    auto note_failure = [&](const Trajectory& tr, const ObjectiveValue& v) {
      if (std::isfinite(v.total)) return;
      ++rep.failed_rollouts;
      if (!tr.reports.empty() && tr.failed_step > 0)
        last_failure = std::string(to_string(tr.reports[static_cast<size_t>(tr.failed_step - 1)].status)) +
                       " at step " + std::to_string(tr.failed_step);
      else
        last_failure = "a non-finite objective";
    };
    if (lbfgs) {
      // adjoint gradient; L-BFGS direction on the free parameters; projected Armijo backtracking
      const auto ts = Clock::now();
      auto g_adj = objective_adjoint_gradient(prob.model, res.trajectory, param, prob.targets, g);
      rep.sensitivity_seconds = since(ts);
      if (!g_adj) {
        res.stop = OptimizerStop::kDerivativesFailed;
        res.stop_detail = "adjoint gradient: " + g_adj.error().message;
        break;
      }
      const Eigen::VectorXd grad = *g_adj;
      if (have_prev) {  // curvature pair from the last accepted step
        const Eigen::VectorXd sv = res.z - z_prev, yv = grad - grad_prev;
        memory.add(sv, yv);
      }
      Eigen::VectorXd pg = grad;
      for (int p = 0; p < P; ++p)
        if ((res.z[p] <= lo[p] + 1e-12 && grad[p] > 0) || (res.z[p] >= hi[p] - 1e-12 && grad[p] < 0)) pg[p] = 0;
      rep.gradient_norm = pg.norm();
      if (rep.gradient_norm == 0) {
        res.stop = OptimizerStop::kStationary;
        break;
      }
      // a stale curvature pair can point the search the wrong way: when no trial along the
      // direction decreases O, the memory is dropped and the search tried once more from the gradient
      for (bool restarted = false;; restarted = true) {
        const Eigen::VectorXd dir = memory.direction(pg);
        double alpha = 1.0;
        for (int trial = 0; trial < opt.max_line_search && !accepted && !cancelled(); ++trial, alpha *= 0.5) {
          const Eigen::VectorXd z_try = (res.z + alpha * dir).cwiseMax(lo).cwiseMin(hi);
          if ((z_try - res.z).norm() == 0) break;
          ++rep.line_search_trials;
          Trajectory tr = simulate(z_try);
          const ObjectiveValue v = evaluate_objective(m, tr, prob.targets, g);
          note_failure(tr, v);
          if (v.total <= res.objective.total + 1e-4 * grad.dot(z_try - res.z) && v.total < res.objective.total) {
            z_prev = res.z;
            grad_prev = grad;
            have_prev = true;
            rep.step_norm = (z_try - res.z).norm();
            res.z = z_try;
            res.trajectory = std::move(tr);
            res.objective = v;
            accepted = true;
          }
        }
        if (accepted || restarted || memory.empty() || cancelled()) break;
        memory.clear();
      }
    } else {
      // sensitivities and the Gauss-Newton model at the current best
      SensitivityOptions so;
      so.threads = opt.sensitivity_threads;
      so.cancel = opt.cancel;
      const auto ts = Clock::now();
      auto jac = trajectory_sensitivities(prob.model, res.trajectory, param, so);
      rep.sensitivity_seconds = since(ts);
      if (!jac) {
        if (jac.error().code == ErrorCode::kCancelled) {
          res.stop = OptimizerStop::kCancelled;
        } else {
          res.stop = OptimizerStop::kDerivativesFailed;
          res.stop_detail = "sensitivities: " + jac.error().message;
        }
        break;
      }
      Eigen::VectorXd grad;
      Eigen::MatrixXd H;
      objective_derivatives(m, res.trajectory, *jac, prob.targets, g, grad, H);
      // bound-active parameters (at a bound with the gradient pushing outward) stay fixed
      std::vector<int> free;
      Eigen::VectorXd pg = grad;
      for (int p = 0; p < P; ++p) {
        const bool at_lo = res.z[p] <= lo[p] + 1e-12 && grad[p] > 0;
        const bool at_hi = res.z[p] >= hi[p] - 1e-12 && grad[p] < 0;
        if (at_lo || at_hi) pg[p] = 0;
        else free.push_back(p);
      }
      rep.gradient_norm = pg.norm();
      if (free.empty() || rep.gradient_norm == 0) {
        res.stop = OptimizerStop::kStationary;
        break;
      }
      const int F = static_cast<int>(free.size());
      Eigen::MatrixXd Hf(F, F);
      Eigen::VectorXd gf(F);
      for (int a = 0; a < F; ++a) {
        gf[a] = grad[free[a]];
        for (int b = 0; b < F; ++b) Hf(a, b) = H(free[a], free[b]);
      }
      // Levenberg-Marquardt (Madsen, Nielsen, Tingleff, "Methods for non-linear least squares
      // problems", 2004, sec. 3.2): the first damping is tau * max diag(J^T J); each round tries
      // kTrialBatch dampings at once (lambda, 10 lambda, ...) on parallel workers; the best
      // decrease is taken and the damping follows the gain ratio (actual / predicted decrease);
      // a round without decrease raises the damping a hundredfold (towards a short gradient step)
      if (lambda < 0) lambda = 1e-3 * std::max(Hf.diagonal().maxCoeff(), 1e-12);
      const Eigen::MatrixXd Hfull = H;
      for (int round = 0; rep.line_search_trials < opt.max_line_search && !accepted && !cancelled(); ++round) {
        std::vector<Eigen::VectorXd> trials;
        std::vector<double> dampings;
        for (int b = 0; b < kTrialBatch; ++b) {
          const double damping = lambda * std::pow(10.0, b);
          Eigen::MatrixXd A = Hf;
          A.diagonal().array() += damping;
          const Eigen::VectorXd df = -A.ldlt().solve(gf);
          if (!df.allFinite()) continue;
          Eigen::VectorXd step = Eigen::VectorXd::Zero(P);
          for (int a = 0; a < F; ++a) step[free[a]] = df[a];
          const Eigen::VectorXd z_try = (res.z + step).cwiseMax(lo).cwiseMin(hi);
          if ((z_try - res.z).norm() == 0) continue;
          trials.push_back(z_try);
          dampings.push_back(damping);
        }
        if (trials.empty()) break;
        rep.line_search_trials += static_cast<int>(trials.size());
        std::vector<Trajectory> trs = simulate_batch(trials);
        int best = -1;
        ObjectiveValue best_v;
        for (size_t i = 0; i < trials.size(); ++i) {
          const ObjectiveValue v = trs[i].states.empty() ? ObjectiveValue{kInf, {}, kInf, kInf}
                                                         : evaluate_objective(m, trs[i], prob.targets, g);
          note_failure(trs[i], v);
          // the best decrease; on a tie the smaller damping (the earlier trial)
          if (std::isfinite(v.total) && v.total < res.objective.total && (best < 0 || v.total < best_v.total)) {
            best = static_cast<int>(i);
            best_v = v;
          }
        }
        if (best < 0) {
          lambda *= std::pow(10.0, kTrialBatch);
          continue;
        }
        const Eigen::VectorXd s_acc = trials[best] - res.z;
        const double predicted = -(grad.dot(s_acc) + 0.5 * s_acc.dot(Hfull * s_acc));
        const double rho = predicted > 0 ? (res.objective.total - best_v.total) / predicted : 0;
        lambda = std::max(dampings[best] * std::max(1.0 / 3, 1 - std::pow(2 * rho - 1, 3)), 1e-12);
        rep.step_norm = s_acc.norm();
        res.z = trials[best];
        res.trajectory = std::move(trs[best]);
        res.objective = best_v;
        accepted = true;
      }
    }
    rep.accepted = accepted;
    rep.objective = res.objective.total;
    rep.com = res.objective.com;
    rep.terms = res.objective.terms;
    rep.slack = res.objective.slack;
    rep.seconds = since(t_it);
    rep.rollout_seconds = rollouts ? rollout_time / rollouts : 0;
    sens_time += rep.sensitivity_seconds;
    iter_time += rep.seconds;
    ++iters_done;
    const double previous = res.iterations.back().objective;
    res.iterations.push_back(rep);
    if (opt.on_iteration) opt.on_iteration(rep, res.z, res.trajectory);
    if (cancelled()) {
      res.stop = OptimizerStop::kCancelled;
      break;
    }
    if (!accepted && !lbfgs && rep.failed_rollouts == 0 && opt.quasi_newton_below > 0 && !cancelled()) {
      lbfgs = true;  // no Gauss-Newton step decreased O: L-BFGS may still
      continue;
    }
    if (!accepted) {
      if (rep.failed_rollouts > 0) {
        res.stop = OptimizerStop::kTrialsFailed;
        res.stop_detail = std::to_string(rep.failed_rollouts) + " of " +
                          std::to_string(rep.line_search_trials) + " trial rollouts did not simulate (last: " +
                          last_failure + "); keeping the best result so far (iteration " +
                          std::to_string(it - 1) + "); smaller contraction bounds or a smaller time step may help";
      } else {
        res.stop = OptimizerStop::kNoDecrease;
      }
      break;
    }
    if (!lbfgs && previous - res.objective.total < opt.quasi_newton_below * previous) {
      lbfgs = true;  // Gauss-Newton crawls: the rest of the iterations are L-BFGS's
      continue;
    }
    if (previous - res.objective.total < opt.relative_tolerance * previous) {
      res.stop = OptimizerStop::kConverged;
      break;
    }
  }
  res.controls = param.controls(res.z);
  res.controls_post = g.mode == ControlMode::kContraction
                          ? zero_slack_controls(m, res.controls, res.trajectory.states)
                          : res.controls;
  // does it keep walking? the best controls over prep + four cycles
  if (last_stage && !cancelled()) {
    const Trajectory four = simulate_controls(repeat_cycles(res.controls, param.timing(), 4));
    if (four.ok()) {
      res.speed_cycles_12 = speed_over_cycles(m, four, param.timing(), 1, 2, &g.target);
      res.speed_cycles_34 = speed_over_cycles(m, four, param.timing(), 3, 4, &g.target);
    } else if (!four.reports.empty()) {
      res.sustained_failure = std::string(to_string(four.reports.back().status)) + " at step " +
                              std::to_string(four.steps()) + " of the four-cycle rollout";
    }
  }
  if (opt.keep_discovery_floor && last_stage && res.discovery && !cancelled())
    keep_discovery_if_faster(res, simulate_controls, prob, param);
  res.total_seconds = since(t_start);
  res.mean_rollout_seconds = rollouts ? rollout_time / rollouts : 0;
  res.mean_sensitivity_seconds = iters_done ? sens_time / iters_done : 0;
  res.mean_iteration_seconds = iters_done ? iter_time / iters_done : 0;
  return res;
}

}  // namespace

Result<OptimizationResult> optimize(const OptimizationProblem& prob, const ControlParameterization& param,
                                    const Eigen::VectorXd& z0, const OptimizerOptions& opt) {
  const auto t_start = Clock::now();
  const double turn = target_turn_deg(prob.targets);
  const int stages = opt.turn_per_stage_deg > 0
                         ? std::max(1, static_cast<int>(std::ceil(std::abs(turn) / opt.turn_per_stage_deg - 1e-9)))
                         : 1;
  if (stages == 1) return optimize_targets(prob, param, z0, opt, true);

  // reports carry the run they belong to: stage 0 the direct run, 1..stages the continuation
  auto stamp = [stages](IterationReport& it, int stage, double stage_turn) {
    it.stage = stage;
    it.stages = stages;
    it.stage_turn_deg = stage_turn;
  };
  OptimizerOptions o = opt;
  auto label = [&](int stage, double stage_turn) {  // the live reports
    if (opt.on_iteration)
      o.on_iteration = [&, stage, stage_turn](const IterationReport& r, const Eigen::VectorXd& zr, const Trajectory& best) {
        IterationReport staged = r;
        stamp(staged, stage, stage_turn);
        opt.on_iteration(staged, zr, best);
      };
  };
  auto mark = [&](OptimizationResult& r, int stage, double stage_turn) {  // the stored ones
    for (IterationReport& it : r.iterations) stamp(it, stage, stage_turn);
  };
  // the direct run first: the gait's own targets from the start (after discovery, if asked)
  label(0, turn);
  auto direct = optimize_targets(prob, param, z0, o, true);
  if (!direct) return direct;
  mark(*direct, 0, turn);
  direct->total_seconds = since(t_start);
  if (direct->stop == OptimizerStop::kCancelled) return direct;
  ContinuationReport cont;
  cont.direct_objective = direct->objective.total;
  cont.direct_heading_change_deg = heading_change_deg(*prob.model, direct->trajectory, prob.gait.timing);
  cont.direct_seconds = direct->total_seconds;

  // then the continuation, from the same start (discovery's pick when it ran)
  Eigen::VectorXd z = direct->discovery ? direct->discovery->z : z0;
  o.discover = false;
  for (int stage = 1; stage <= stages; ++stage) {
    const bool last = stage == stages;
    OptimizationProblem p = prob;
    if (!last) p.targets = partly_turned_targets(prob.targets, static_cast<double>(stage) / stages);
    const double stage_turn = last ? turn : target_turn_deg(p.targets);
    label(stage, stage_turn);
    const auto t_stage = Clock::now();
    auto res = optimize_targets(p, param, z, o, last);
    if (!res) {  // cannot happen from controls that simulated, but the direct result stands
      cont.failure = "stage " + std::to_string(stage) + ": " + res.error().message;
      break;
    }
    cont.stages.push_back({stage_turn, static_cast<int>(res->iterations.size()) - 1, res->objective.total,
                           heading_change_deg(*prob.model, res->trajectory, prob.gait.timing), since(t_stage)});
    if (res->stop == OptimizerStop::kCancelled) {
      direct->stop = OptimizerStop::kCancelled;
      direct->stop_detail = "during the continuation's stage " + std::to_string(stage) + "; the direct run's result is kept";
      break;
    }
    if (!last) {
      z = res->z;
      continue;
    }
    // the better of the two on the gait's own targets
    if (res->objective.total < direct->objective.total) {
      mark(*res, stage, stage_turn);
      res->discovery = direct->discovery;
      cont.kept = true;
      res->continuation = std::move(cont);
      res->total_seconds = since(t_start);
      return res;
    }
  }
  direct->continuation = std::move(cont);
  direct->total_seconds = since(t_start);
  return direct;
}

}  // namespace sinew
