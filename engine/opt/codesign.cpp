// One file, read whole: the joint Gauss-Newton iteration over keyframes and cable points, its
// trial rollouts and the re-binding between iterations share the loop state (the bound design,
// its model, rollout and objective).
#include "opt/codesign.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>

#include <Eigen/Dense>

#include "diff/design_sensitivity.hpp"
#include "model/compile.hpp"
#include "spec/motor_defaults.hpp"

namespace sinew {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// the designed robot simulated as the optimizer does a gait: settled, targets from its COM
struct Evaluation {
  bool ok = false;
  DesignRollout rollout;
  std::vector<Eigen::Vector3d> targets;
  ObjectiveValue gait;
  double regularizer = 0, total = kInf;
};

}  // namespace

std::vector<CableDesignReport> cable_design_report(const Model& m) {
  std::vector<CableDesignReport> out;
  const Eigen::VectorXd X = m.rest_positions();
  for (int ci = 0; ci < static_cast<int>(m.cables.size()); ++ci) {
    CableDesignReport r;
    r.name = m.cables[ci].name;
    r.points = cable_point_positions(m, ci, X);
    r.length = cable_length(m, ci, X);
    r.turning_deg = cable_turning(r.points) * 180 / M_PI;
    r.min_spacing = cable_min_spacing(r.points);
    r.departure = cable_surface_departure(m, r.points);
    out.push_back(std::move(r));
  }
  return out;
}

double design_regularizer(const CableDesign& design, const Eigen::VectorXd& d, const CodesignOptions& o,
                          Eigen::VectorXd* gradient, Eigen::MatrixXd* hessian) {
  const int D = design.num_parameters();
  // residuals r and their Jacobian: F_R = sum r^2, gradient 2 J^T r, Gauss-Newton 2 J^T J
  std::vector<double> r;
  std::vector<Eigen::RowVectorXd> J;
  const double st = std::sqrt(o.turning_weight), sg = std::sqrt(o.spacing_weight);
  auto tangent = [&](int i, const Eigen::Vector3d& dP, Eigen::RowVectorXd& row) {
    row[2 * i] += dP.dot(design.points[i].e1);
    row[2 * i + 1] += dP.dot(design.points[i].e2);
  };
  for (size_t c = 0; c < design.point_index.size(); ++c) {
    const auto& idx = design.point_index[c];
    const auto P = design_point_positions(design, static_cast<int>(c), d);
    if (o.turning_weight > 0 && P.size() > 2) {
      std::vector<Eigen::Vector3d> g;
      const double T = cable_turning(P, &g);
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(D);
      for (size_t j = 0; j < P.size(); ++j) tangent(idx[j], st * g[j], row);
      r.push_back(st * T);
      J.push_back(row);
    }
    if (o.spacing_weight > 0 && o.min_spacing > 0)
      for (size_t j = 0; j + 1 < P.size(); ++j) {
        const Eigen::Vector3d s = P[j + 1] - P[j];
        const double len = s.norm();
        if (len >= o.min_spacing || len <= 0) continue;
        Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(D);
        const Eigen::Vector3d dl = s / len;  // d|s|/dP_{j+1}
        tangent(idx[j + 1], -sg / o.min_spacing * dl, row);
        tangent(idx[j], sg / o.min_spacing * dl, row);
        r.push_back(sg * (o.min_spacing - len) / o.min_spacing);
        J.push_back(row);
      }
  }
  double F = 0;
  if (gradient) gradient->setZero(D);
  if (hessian) hessian->setZero(D, D);
  for (size_t i = 0; i < r.size(); ++i) {
    F += r[i] * r[i];
    if (gradient) *gradient += 2 * r[i] * J[i].transpose();
    if (hessian) *hessian += 2 * J[i].transpose() * J[i];
  }
  return F;
}

Result<CodesignResult> codesign(const RobotSpec& spec_in, const TetMesh& mesh, const GaitSettings& g,
                                const Eigen::VectorXd& z0, const CodesignOptions& o) {
  const auto t_start = Clock::now();
  RobotSpec spec = spec_in;
  spec.ground.incline_deg = g.incline_deg;
  auto compiled = compile_model(spec, mesh);
  if (!compiled) return compiled.error();
  std::shared_ptr<const Model> model = *compiled;
  if (model->cables.empty()) return Error::invalid("co-design: the robot has no cables whose points could move");
  ControlParameterization param(*model, g.timing, g.symmetric);
  if (g.mode == ControlMode::kTension) param.set_uniform_bounds(0.0, g.max_tension);
  const int P = param.num_parameters();
  if (z0.size() != P) return Error::invalid("co-design: expected " + std::to_string(P) + " initial parameters");
  const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();

  CodesignResult res;
  {
    // one spec point per model point (compile drops exact duplicates), bound as the model binds them
    const CableDesign start = cable_design(*model);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(start.num_parameters());
    res.start_spec = cable_design_spec(spec_in, *model, start, zero, true);
    spec = cable_design_spec(spec, *model, start, zero, false);
    auto again = compile_model(spec, mesh);
    if (!again) return again.error();
    model = *again;
  }
  res.start_design = cable_design_report(*model);

  double rollout_time = 0;
  int rollouts = 0;
  std::mutex mu;
  auto evaluate = [&](std::shared_ptr<const Model> m, const CableDesign& design, const Eigen::VectorXd& d,
                      const Eigen::VectorXd& z) {
    const auto t0 = Clock::now();
    Evaluation e;
    DesignRolloutOptions ro;
    ro.mode = g.mode;
    ro.cancel = o.cancel;
    auto r = design_rollout(std::move(m), param.controls(z), ro);
    {
      std::lock_guard<std::mutex> lock(mu);
      rollout_time += since(t0);
      ++rollouts;
    }
    if (!r) return e;
    e.rollout = std::move(*r);
    const Model& mm = *e.rollout.model;
    e.targets = target_com(g.target, center_of_mass(mm, e.rollout.settling.states.back()), g.timing, mm.time_step);
    e.gait = evaluate_objective(mm, e.rollout.trajectory, e.targets, g);
    e.regularizer = design_regularizer(design, d, o);
    e.total = e.gait.total + e.regularizer;
    e.ok = std::isfinite(e.total);
    return e;
  };
  auto cancelled = [&] { return o.cancel && o.cancel->load(); };

  Eigen::VectorXd z = z0.cwiseMax(lo).cwiseMin(hi);
  CableDesign design = cable_design(*model);
  Evaluation cur = evaluate(model, design, Eigen::VectorXd::Zero(design.num_parameters()), z);
  if (!cur.ok) return Error::solver("co-design: the starting design and controls do not simulate");
  {
    CodesignIteration it0;
    it0.objective = cur.total;
    it0.gait_objective = cur.gait.total;
    it0.regularizer = cur.regularizer;
    it0.terms = cur.gait.terms;
    it0.com = cur.gait.com;
    it0.slack = cur.gait.slack;
    it0.accepted = true;
    it0.seconds = since(t_start);
    res.iterations.push_back(it0);
    if (o.on_iteration) {
      it0.model = model;
      it0.z = z;
      it0.trajectory = &cur.rollout.trajectory;
      o.on_iteration(it0);
      it0.trajectory = nullptr;
    }
  }
  double lambda = -1, sens_time = 0, iter_time = 0;
  int iters = 0;
  res.stop = "iteration limit";
  for (int iter = 1; iter <= o.max_iterations; ++iter) {
    if (cancelled()) {
      res.stop = "cancelled";
      break;
    }
    const auto t_it = Clock::now();
    CodesignIteration rep;
    rep.iteration = iter;
    const int D = design.num_parameters(), W = P + D;
    // the Jacobians over [z; d] at d = 0 (the current binding)
    DesignSensitivityOptions so;
    so.sensitivity.threads = o.threads;
    so.sensitivity.cancel = o.cancel;
    const auto ts = Clock::now();
    auto jac = design_trajectory_sensitivities(cur.rollout, design, &param, so);
    rep.sensitivity_seconds = since(ts);
    if (!jac) {
      // a cancel lands in the sensitivity pass too: that is a cancel, not a failure
      res.stop = cancelled() ? std::string("cancelled") : "derivatives failed: " + jac.error().message;
      break;
    }
    // the targets follow the settled COM: the COM residuals' Jacobian is dCOM_k - dCOM_settled
    for (auto& J : jac->trajectory.com) J -= jac->settled_com;
    Eigen::VectorXd grad;
    Eigen::MatrixXd H;
    objective_derivatives(*cur.rollout.model, cur.rollout.trajectory, jac->trajectory, cur.targets, g, grad, H);
    {
      Eigen::VectorXd gr;
      Eigen::MatrixXd Hr;
      design_regularizer(design, Eigen::VectorXd::Zero(D), o, &gr, &Hr);
      grad.tail(D) += gr;
      H.bottomRightCorner(D, D) += Hr;
    }
    // bounds: the controls' own, the design's trust region around the current binding
    Eigen::VectorXd wlo(W), whi(W), w = Eigen::VectorXd::Zero(W);
    wlo << lo, Eigen::VectorXd::Constant(D, -o.trust_radius);
    whi << hi, Eigen::VectorXd::Constant(D, o.trust_radius);
    w.head(P) = z;
    std::vector<int> free;
    for (int p = 0; p < W; ++p) {
      const bool at_lo = w[p] <= wlo[p] + 1e-12 && grad[p] > 0, at_hi = w[p] >= whi[p] - 1e-12 && grad[p] < 0;
      if (!(at_lo || at_hi)) free.push_back(p);
    }
    if (free.empty()) {
      res.stop = "stationary";
      break;
    }
    const int F = static_cast<int>(free.size());
    Eigen::MatrixXd Hf(F, F);
    Eigen::VectorXd gf(F);
    for (int a = 0; a < F; ++a) {
      gf[a] = grad[free[a]];
      for (int b = 0; b < F; ++b) Hf(a, b) = H(free[a], free[b]);
    }
    if (lambda < 0) lambda = 1e-3 * std::max(Hf.diagonal().maxCoeff(), 1e-12);
    bool accepted = false;
    while (rep.trials < o.max_trials && !accepted && !cancelled()) {
      // two dampings at once, one worker each
      std::vector<Eigen::VectorXd> trials;
      std::vector<double> dampings;
      for (int b = 0; b < 2; ++b) {
        const double damping = lambda * std::pow(10.0, b);
        Eigen::MatrixXd A = Hf;
        A.diagonal().array() += damping;
        const Eigen::VectorXd df = -A.ldlt().solve(gf);
        if (!df.allFinite()) continue;
        Eigen::VectorXd step = Eigen::VectorXd::Zero(W);
        for (int a = 0; a < F; ++a) step[free[a]] = df[a];
        const Eigen::VectorXd wt = (w + step).cwiseMax(wlo).cwiseMin(whi);
        if ((wt - w).norm() == 0) continue;
        trials.push_back(wt);
        dampings.push_back(damping);
      }
      if (trials.empty()) break;
      rep.trials += static_cast<int>(trials.size());
      std::vector<Evaluation> evals(trials.size());
      {
        std::vector<std::thread> th;
        for (size_t i = 0; i < trials.size(); ++i)
          th.emplace_back([&, i] {
            const Eigen::VectorXd dt = trials[i].tail(D);
            evals[i] = evaluate(apply_cable_design(*model, design, dt), design, dt, trials[i].head(P));
          });
        for (auto& t : th) t.join();
      }
      int best = -1;
      for (size_t i = 0; i < evals.size(); ++i)
        if (evals[i].ok && evals[i].total < cur.total && (best < 0 || evals[i].total < evals[best].total))
          best = static_cast<int>(i);
      if (best < 0) {
        lambda *= 100;
        continue;
      }
      const Eigen::VectorXd s = trials[best] - w;
      const double predicted = -(grad.dot(s) + 0.5 * s.dot(H * s));
      const double rho = predicted > 0 ? (cur.total - evals[best].total) / predicted : 0;
      const Eigen::VectorXd d_new = trials[best].tail(D);
      // bound afresh: a point that left its triangle goes to the closest surface point
      bool left = false;
      for (int i = 0; i < D / 2; ++i) left = left || design_min_weight(design, i, d_new) < -1e-12;
      RobotSpec next_spec = cable_design_spec(spec, *model, design, d_new, false);
      auto next_model = compile_model(next_spec, mesh);
      if (!next_model) {
        lambda *= 100;
        continue;
      }
      // the spacing floor holds outright: a step that brings a cable's points closer than
      // min_spacing (where they were not already) is refused, whatever the penalty says
      bool too_close = false;
      {
        const Eigen::VectorXd X = model->rest_positions();
        for (int ci = 0; ci < static_cast<int>(model->cables.size()); ++ci) {
          const double before = cable_min_spacing(cable_point_positions(*model, ci, X));
          const double after = cable_min_spacing(cable_point_positions(**next_model, ci, X));
          if (after < o.min_spacing && after < before) too_close = true;
        }
      }
      if (too_close) {
        lambda *= 100;
        continue;
      }
      CableDesign next_design = cable_design(**next_model);
      Evaluation next = left ? evaluate(*next_model, next_design, Eigen::VectorXd::Zero(next_design.num_parameters()),
                                        trials[best].head(P))
                             : std::move(evals[best]);
      if (left) ++rep.trials;
      if (!left) {  // the same points: the trial's rollout is the bound design's, on its own model
        next.rollout.model = *next_model;
        next.regularizer = design_regularizer(next_design, Eigen::VectorXd::Zero(next_design.num_parameters()), o);
        next.total = next.gait.total + next.regularizer;
      }
      if (!next.ok || next.total >= cur.total) {  // the projection undid the decrease: a shorter step
        lambda *= 100;
        continue;
      }
      for (int i = 0; i < D / 2; ++i) {
        rep.max_point_move = std::max(rep.max_point_move, d_new.segment<2>(2 * i).norm());
        if (next_spec.cables[design.points[i].cable].points[design.points[i].point].triangle !=
            spec.cables[design.points[i].cable].points[design.points[i].point].triangle)
          ++rep.rebound;
      }
      lambda = std::max(dampings[best] * std::max(1.0 / 3, 1 - std::pow(2 * rho - 1, 3)), 1e-12);
      spec = std::move(next_spec);
      model = *next_model;
      design = std::move(next_design);
      z = trials[best].head(P);
      cur = std::move(next);
      accepted = true;
    }
    rep.accepted = accepted;
    rep.objective = cur.total;
    rep.gait_objective = cur.gait.total;
    rep.regularizer = cur.regularizer;
    rep.terms = cur.gait.terms;
    rep.com = cur.gait.com;
    rep.slack = cur.gait.slack;
    rep.seconds = since(t_it);
    rep.rollout_seconds = rollouts ? rollout_time / rollouts : 0;
    sens_time += rep.sensitivity_seconds;
    iter_time += rep.seconds;
    ++iters;
    const double previous = res.iterations.back().objective;
    res.iterations.push_back(rep);
    if (o.on_iteration) {
      rep.model = model;
      rep.z = z;
      rep.trajectory = &cur.rollout.trajectory;
      o.on_iteration(rep);
    }
    if (cancelled()) {
      res.stop = "cancelled";
      break;
    }
    if (!accepted) {
      res.stop = "no decrease found (converged or stuck)";
      break;
    }
    if (previous - cur.total < o.relative_tolerance * previous) {
      res.stop = "converged (relative decrease below tolerance)";
      break;
    }
  }

  res.model = model;
  res.z = z;
  res.controls = param.controls(z);
  res.trajectory = cur.rollout.trajectory;
  res.rest_state = cur.rollout.settling.states.back();
  res.targets = cur.targets;
  res.objective = cur.gait;
  res.regularizer = cur.regularizer;
  res.found_design = cable_design_report(*model);
  // the robot file: points by position; each motor's range refitted to its shortest cable
  RobotSpec found = cable_design_spec(spec_in, *model, design, Eigen::VectorXd::Zero(design.num_parameters()), true);
  for (size_t mi = 0; mi < found.motors.size() && mi < model->motors.size(); ++mi) {
    double shortest = kInf;
    for (int ci : model->motors[mi].cables) shortest = std::min(shortest, model->cables[ci].assembly_length);
    if (!std::isfinite(shortest)) continue;
    const ContractionBounds b = contraction_bounds_for_cable(shortest);
    MotorSpec& ms = found.motors[mi];
    const double umin = res.controls.col(static_cast<Eigen::Index>(mi)).minCoeff();
    const double umax = res.controls.col(static_cast<Eigen::Index>(mi)).maxCoeff();
    char note[300];
    std::snprintf(note, sizeof note,
                  "motor %s: contraction range %.1f..%.1f mm refitted to its cable (%.1f mm at rest): %.1f..%.1f mm%s",
                  ms.name.c_str(), ms.min_contraction * 1e3, ms.max_contraction * 1e3, shortest * 1e3, b.min * 1e3,
                  b.max * 1e3,
                  (umin < b.min - 1e-9 || umax > b.max + 1e-9) ? "; the controls found go beyond it (re-optimize the gait on the new robot)" : "");
    res.notes.push_back(note);
    ms.min_contraction = b.min;
    ms.max_contraction = b.max;
  }
  res.found_spec = found;
  res.total_seconds = since(t_start);
  res.mean_iteration_seconds = iters ? iter_time / iters : 0;
  res.mean_sensitivity_seconds = iters ? sens_time / iters : 0;
  return res;
}

IterationReport iteration_report(const CodesignIteration& it) {
  IterationReport r;
  r.iteration = it.iteration;
  r.objective = it.objective;
  r.com = it.com;
  r.slack = it.slack;
  r.terms = it.terms;
  r.accepted = it.accepted;
  r.line_search_trials = it.trials;
  r.seconds = it.seconds;
  r.sensitivity_seconds = it.sensitivity_seconds;
  r.rollout_seconds = it.rollout_seconds;
  return r;
}

}  // namespace sinew
