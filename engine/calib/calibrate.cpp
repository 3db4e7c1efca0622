// One file, read whole: Levenberg-Marquardt on log-parameters and the simulation it
// differentiates (settling and the played rollout, their parameter Jacobians) share one state;
// the rigid alignment and the report are the small functions around it.
#include "calib/calibrate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <sstream>

#include <Eigen/Dense>
#include <Eigen/SVD>

#include "diff/sensitivity.hpp"
#include "mesh/mesh_io.hpp"
#include "model/compile.hpp"
#include "sim/rollout.hpp"
#include "sim/simulator.hpp"
#include "sim/step_problem.hpp"

namespace sinew {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

// --- simulation of the markers and their parameter Jacobians ---------------------------------

namespace {

constexpr int kMaxSettleSteps = 400;
constexpr double kSettleSpeed = 1e-4;  // [m/s], settle's default

struct Simulated {
  int settle_steps = 0;
  double settle_speed = 0;
  Eigen::MatrixXd markers;          // (K + 1) by 3M: step 0 is the settled state
  std::vector<Eigen::MatrixXd> jac; // K + 1 entries of 3M by P: d markers / d log(parameter)
};

Eigen::MatrixXd marker_rows(const Model& m, const Eigen::MatrixXd& X) {
  const int M = static_cast<int>(m.markers.size());
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(3 * M, X.cols());
  for (int j = 0; j < M; ++j)
    for (int a = 0; a < 3; ++a) out.middleRows<3>(3 * j) += m.markers[j].weights[a] * X.middleRows<3>(3 * m.markers[j].nodes[a]);
  return out;
}

Result<Simulated> simulate(const Model& base, const std::vector<ModelParameter>& fit, const Eigen::VectorXd& values,
                           const Eigen::MatrixXd& controls, bool want_jacobian, int threads,
                           const std::atomic<bool>* cancel) {
  auto copy = std::make_shared<Model>(base);
  for (size_t j = 0; j < fit.size(); ++j) set_model_parameter(*copy, fit[j], values[static_cast<Eigen::Index>(j)]);
  const std::shared_ptr<const Model> model = copy;
  const Model& m = *model;
  Simulator sim(model);
  sim.options().cancel = cancel;
  const int Mo = m.num_motors(), M = static_cast<int>(m.markers.size());
  auto describe = [&] {
    std::string s;
    for (size_t j = 0; j < fit.size(); ++j)
      s += (j ? ", " : "") + std::string(parameter_name(fit[j])) + " = " + num(values[static_cast<Eigen::Index>(j)]);
    return s;
  };

  // settling from the rest shape under zero controls, recorded so it can be differentiated
  Trajectory st;
  const Eigen::VectorXd rest = m.rest_positions();
  st.initial_prev = rest;
  st.states.push_back(rest);
  Simulated out;
  const SettleResult settled = settle(sim, rest, kMaxSettleSteps, kSettleSpeed, cancel, &st);
  if (settled.cancelled) return Error{ErrorCode::kCancelled, "calibration cancelled"};
  if (!succeeded(settled.status))
    return Error::solver("settling did not converge at step " + std::to_string(settled.steps) + " (" +
                         to_string(settled.status) + ") with " + describe());
  out.settle_speed = settled.max_speed;
  st.controls = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(st.reports.size()), Mo);
  out.settle_steps = st.steps();
  const Eigen::VectorXd& xs = st.states.back();

  // the played controls from the settled state at rest (as `simulate` starts)
  RolloutOptions ro;
  if (cancel) ro.on_step = [cancel](int, const StepReport&) { return !cancel->load(); };
  const Trajectory tr = rollout(sim, xs, xs, controls, ro);
  if (tr.cancelled) return Error{ErrorCode::kCancelled, "calibration cancelled"};
  if (!tr.ok())
    return Error::solver("the played controls do not simulate with " + describe() + ": step " +
                         std::to_string(tr.failed_step) + " did not converge");
  const int K = tr.steps();
  out.markers.resize(K + 1, 3 * M);
  for (int k = 0; k <= K; ++k)
    for (int j = 0; j < M; ++j) out.markers.block<1, 3>(k, 3 * j) = marker_position(m, j, tr.states[k]).transpose();
  if (!want_jacobian) return out;

  // d grad Phi_k / d log p_j = p_j d grad Phi_k / d p_j: the direct dependence of every step
  const int P = static_cast<int>(fit.size());
  auto direct = [&](int, const StepProblem& p, const Eigen::VectorXd& xk, const StepCouplings&) -> Eigen::MatrixXd {
    Eigen::MatrixXd D(xk.size(), P);
    for (int j = 0; j < P; ++j) D.col(j) = values[j] * step_parameter_derivative(p, xk, fit[j]);
    return D;
  };
  SensitivityOptions so;
  so.threads = threads;
  so.cancel = cancel;
  Eigen::MatrixXd XS;
  RecurrenceInputs a;
  a.columns = P;
  a.direct = direct;
  const int S = st.steps();
  a.on_state = [&](int k, const Eigen::MatrixXd& X) {
    if (k == S) XS = X;
  };
  if (auto r = solve_sensitivity_recurrence(m, st, a, so); !r) return r.error();
  out.jac.assign(K + 1, Eigen::MatrixXd());
  out.jac[0] = marker_rows(m, XS);
  RecurrenceInputs b;
  b.columns = P;
  b.direct = direct;
  b.X0 = XS;
  b.X_prev = XS;  // x_{-1} = x_0 = the settled state
  b.on_state = [&](int k, const Eigen::MatrixXd& X) { out.jac[k] = marker_rows(m, X); };
  if (auto r = solve_sensitivity_recurrence(m, tr, b, so); !r) return r.error();
  return out;
}

// one compared observation: robot marker j at tracking frame f, between steps k and k + 1
struct Observation {
  int frame, marker, k;
  double alpha;
  Eigen::Vector3d target;  // in the robot's frame
};

Eigen::VectorXd residuals(const std::vector<Observation>& obs, const Simulated& s) {
  Eigen::VectorXd r(3 * static_cast<Eigen::Index>(obs.size()));
  for (size_t i = 0; i < obs.size(); ++i) {
    const Observation& o = obs[i];
    const Eigen::Vector3d p = (1 - o.alpha) * s.markers.block<1, 3>(o.k, 3 * o.marker).transpose() +
                              o.alpha * s.markers.block<1, 3>(o.k + 1, 3 * o.marker).transpose();
    r.segment<3>(3 * static_cast<Eigen::Index>(i)) = p - o.target;
  }
  return r;
}

Eigen::MatrixXd jacobian(const std::vector<Observation>& obs, const Simulated& s, int P) {
  Eigen::MatrixXd J(3 * static_cast<Eigen::Index>(obs.size()), P);
  for (size_t i = 0; i < obs.size(); ++i) {
    const Observation& o = obs[i];
    J.middleRows<3>(3 * static_cast<Eigen::Index>(i)) =
        (1 - o.alpha) * s.jac[o.k].middleRows<3>(3 * o.marker) + o.alpha * s.jac[o.k + 1].middleRows<3>(3 * o.marker);
  }
  return J;
}

// p_robot = R p_track + t minimizing the squared distances (Kabsch), reflections excluded
Result<RigidAlignment> fit_rigid(const std::vector<Eigen::Vector3d>& track, const std::vector<Eigen::Vector3d>& robot) {
  const size_t n = track.size();
  Eigen::Vector3d ct = Eigen::Vector3d::Zero(), cr = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    ct += track[i] / static_cast<double>(n);
    cr += robot[i] / static_cast<double>(n);
  }
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd centred(3, n);
  for (size_t i = 0; i < n; ++i) {
    H += (track[i] - ct) * (robot[i] - cr).transpose();
    centred.col(static_cast<Eigen::Index>(i)) = track[i] - ct;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> spread(centred);
  if (n < 3 || spread.singularValues()[1] < 1e-6 * std::max(spread.singularValues()[0], 1e-12))
    return Error::invalid("--align rigid needs at least 3 markers that are not on one line, seen in the same frame");
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  RigidAlignment a;
  a.rotation = svd.matrixV() * D * svd.matrixU().transpose();
  a.translation = cr - a.rotation * ct;
  double ss = 0;
  for (size_t i = 0; i < n; ++i) ss += (a.rotation * track[i] + a.translation - robot[i]).squaredNorm();
  a.rms_m = std::sqrt(ss / static_cast<double>(n));
  return a;
}

// the tracking column of each robot marker: the same name, or the name after an asset prefix ("Puppy:m1")
std::vector<int> match_markers(const Model& m, const TrackingData& t) {
  std::vector<int> col(m.markers.size(), -1);
  for (size_t j = 0; j < m.markers.size(); ++j) {
    col[j] = t.marker_index(m.markers[j].name);
    if (col[j] >= 0) continue;
    for (size_t c = 0; c < t.markers.size(); ++c) {
      const std::string& n = t.markers[c];
      const size_t colon = n.rfind(':');
      if (colon != std::string::npos && n.substr(colon + 1) == m.markers[j].name) col[j] = static_cast<int>(c);
    }
  }
  return col;
}

double half_squared(const Eigen::VectorXd& r) { return 0.5 * r.squaredNorm(); }

}  // namespace

// --- the fit -------------------------------------------------------------------------------

Result<CalibrationReport> calibrate(const RobotSpec& spec, const TetMesh& mesh, const Eigen::MatrixXd& controls,
                                    const TrackingData& tracking, const CalibrationOptions& opt,
                                    const std::function<void(const CalibrationIteration&)>& on_iteration) {
  const auto t0 = Clock::now();
  CalibrationReport rep;
  if (opt.fit.empty()) return Error::invalid("calibrate: name at least one parameter to fit");
  if (spec.markers.empty())
    return Error::invalid("calibrate: the robot file has no markers; add \"markers\": [{\"name\": ..., \"position\": [x, y, z]}] "
                          "with the names the tracking file uses");
  auto compiled = compile_model(spec, mesh);
  if (!compiled) return compiled.error();
  const Model& base = **compiled;
  if (controls.cols() != base.num_motors())
    return Error::invalid("calibrate: the controls have " + std::to_string(controls.cols()) + " columns, the robot " +
                          std::to_string(base.num_motors()) + " motors");
  if (controls.rows() < 1) return Error::invalid("calibrate: the controls have no steps");
  if (!controls.allFinite()) return Error::invalid("calibrate: the controls hold a non-finite value");
  const int P = static_cast<int>(opt.fit.size());
  Eigen::VectorXd lo(P), hi(P), value(P);
  for (int j = 0; j < P; ++j) {
    const ModelParameter p = opt.fit[j];
    value[j] = parameter_value(spec, p);
    const ParameterBounds b = parameter_bounds(spec, p);
    lo[j] = b.lo;
    hi[j] = b.hi;
    if (!(value[j] > 0))
      return Error::invalid("calibrate: " + parameter_field(spec, p) + " is " + num(value[j]) +
                            "; the fit works on log-parameters, so give it a positive starting value (for damping, say 10 Pa s)");
    if (p == ModelParameter::kMotorMass && base.motor_nodes.empty())
      return Error::invalid("calibrate: motor_mass.mass cannot be fitted: the robot has no motor assembly mass to scale");
    if (p == ModelParameter::kCableStiffness && base.cables.empty())
      return Error::invalid("calibrate: cable_stiffness cannot be fitted: the robot has no cables");
    value[j] = std::clamp(value[j], lo[j], hi[j]);
  }

  // markers: robot's against the tracking file's
  const std::vector<int> column = match_markers(base, tracking);
  {
    std::string missing, used;
    for (size_t j = 0; j < column.size(); ++j)
      if (column[j] < 0) missing += (missing.empty() ? "" : ", ") + base.markers[j].name;
    std::vector<bool> taken(tracking.markers.size(), false);
    for (int c : column)
      if (c >= 0) taken[static_cast<size_t>(c)] = true;
    std::string extra;
    for (size_t c = 0; c < taken.size(); ++c)
      if (!taken[c]) extra += (extra.empty() ? "" : ", ") + tracking.markers[c];
    if (std::all_of(column.begin(), column.end(), [](int c) { return c < 0; })) {
      std::string robot_names, track_names;
      for (const auto& mk : base.markers) robot_names += (robot_names.empty() ? "" : ", ") + mk.name;
      for (const auto& n : tracking.markers) track_names += (track_names.empty() ? "" : ", ") + n;
      return Error::invalid("calibrate: no marker of the robot file (" + robot_names + ") is in the tracking file (" +
                            track_names + "); name the robot's markers as the tracking system does");
    }
    if (!missing.empty()) rep.warnings.push_back("robot markers not in the tracking file (not compared): " + missing);
    if (!extra.empty()) rep.warnings.push_back("tracked markers not in the robot file (ignored): " + extra);
  }

  // the first evaluation (it also gives the alignment's reference)
  Eigen::VectorXd theta = value.array().log();
  const Eigen::VectorXd theta_lo = lo.array().log(), theta_hi = hi.array().log();
  auto evaluate = [&](const Eigen::VectorXd& th, bool jac) {
    return simulate(base, opt.fit, th.array().exp().matrix(), controls, jac, opt.threads, opt.cancel);
  };
  auto first = evaluate(theta, true);
  if (!first) return first.error();
  const int K = static_cast<int>(controls.rows());
  const double h = base.time_step, horizon = K * h;

  // observations within the simulated time
  rep.time_offset = opt.time_offset;
  std::vector<Observation> obs;
  int outside = 0;
  for (int f = 0; f < tracking.frames(); ++f) {
    const double ts = tracking.times[f] - opt.time_offset;
    if (ts < -1e-9 || ts > horizon + 1e-9) {
      ++outside;
      continue;
    }
    const int k = std::clamp(static_cast<int>(std::floor(ts / h)), 0, K - 1);
    const double alpha = std::clamp(ts / h - k, 0.0, 1.0);
    for (size_t j = 0; j < column.size(); ++j)
      if (column[j] >= 0 && tracking.seen(f, column[j]))
        obs.push_back({f, static_cast<int>(j), k, alpha, tracking.positions.block<1, 3>(f, 3 * column[j]).transpose()});
  }
  if (outside > 0)
    rep.warnings.push_back(std::to_string(outside) + " of " + std::to_string(tracking.frames()) +
                           " tracking frames lie outside the simulated 0.." + num(horizon) + " s (time offset " +
                           num(opt.time_offset) + " s) and are not compared");
  if (static_cast<int>(obs.size()) < P)
    return Error::invalid("calibrate: only " + std::to_string(obs.size()) + " marker observations fall within the " +
                          num(horizon) + " s the controls play (time offset " + num(opt.time_offset) +
                          " s): check --time-offset and that the controls are the ones played");

  // rigid alignment of the tracking frame on the earliest frame seeing 3 or more markers
  if (opt.align_rigid) {
    std::vector<Eigen::Vector3d> tp, rp;
    int frame = -1;
    for (size_t i = 0; i < obs.size(); ++i) {
      if (frame >= 0 && obs[i].frame != frame) break;
      size_t count = 0;
      for (size_t q = i; q < obs.size() && obs[q].frame == obs[i].frame; ++q) ++count;
      if (frame < 0 && count < 3) continue;
      frame = obs[i].frame;
      const Observation& o = obs[i];
      tp.push_back(o.target);
      rp.push_back((1 - o.alpha) * first->markers.block<1, 3>(o.k, 3 * o.marker).transpose() +
                   o.alpha * first->markers.block<1, 3>(o.k + 1, 3 * o.marker).transpose());
    }
    if (frame < 0) return Error::invalid("--align rigid: no tracking frame within the rollout sees 3 or more markers");
    auto a = fit_rigid(tp, rp);
    if (!a) return a.error();
    rep.alignment = *a;
    for (Observation& o : obs) o.target = a->rotation * o.target + a->translation;
  }
  rep.observations = static_cast<int>(obs.size());
  const Eigen::Index n_res = 3 * static_cast<Eigen::Index>(obs.size());

  // Levenberg-Marquardt on theta = log p within bounds (Madsen, Nielsen, Tingleff 2004)
  Simulated cur = std::move(*first);
  Eigen::VectorXd r = residuals(obs, cur);
  Eigen::MatrixXd J = jacobian(obs, cur, P);
  const Eigen::VectorXd r_before = r;
  double f = half_squared(r);
  auto rms = [&](const Eigen::VectorXd& res) { return std::sqrt(res.squaredNorm() / static_cast<double>(obs.size())); };
  auto record = [&](int it, double lambda) {
    CalibrationIteration ci;
    ci.iteration = it;
    ci.objective = f;
    ci.rms_error_m = rms(r);
    for (int j = 0; j < P; ++j) ci.values.push_back(std::exp(theta[j]));
    ci.damping = lambda;
    ci.seconds = since(t0);
    rep.iterations.push_back(ci);
    if (on_iteration) on_iteration(ci);
  };
  double lambda = 1e-3, nu = 2;
  record(0, 0);
  rep.stop_reason = "iteration limit";
  for (int it = 1; it <= opt.max_iterations; ++it) {
    if (opt.cancel && opt.cancel->load()) {
      rep.cancelled = true;
      rep.stop_reason = "cancelled";
      break;
    }
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    if (g.cwiseAbs().maxCoeff() <= 1e-14 * std::max(f, 1e-300)) {
      rep.stop_reason = "converged (gradient zero)";
      break;
    }
    bool accepted = false;
    for (int trial = 0; trial < 12 && !accepted; ++trial) {
      Eigen::MatrixXd Ad = A;
      Ad.diagonal() += lambda * A.diagonal().cwiseMax(1e-12 * A.diagonal().maxCoeff());
      Eigen::VectorXd step = Ad.ldlt().solve(-g);
      const Eigen::VectorXd theta_new = (theta + step).cwiseMax(theta_lo).cwiseMin(theta_hi);
      step = theta_new - theta;
      if (step.cwiseAbs().maxCoeff() < 1e-9) {
        rep.stop_reason = "converged (step below 1e-9 in log-parameters)";
        it = opt.max_iterations + 1;
        break;
      }
      const double predicted = -(g.dot(step) + 0.5 * step.dot(A * step));
      auto next = evaluate(theta_new, true);
      if (!next && next.error().code == ErrorCode::kCancelled) {
        rep.cancelled = true;
        rep.stop_reason = "cancelled";
        it = opt.max_iterations + 1;
        break;
      }
      double f_new = std::numeric_limits<double>::infinity();
      Eigen::VectorXd r_new;
      if (next) {
        r_new = residuals(obs, *next);
        f_new = half_squared(r_new);
      }
      const double rho = predicted > 0 ? (f - f_new) / predicted : -1;
      if (next && f_new < f) {
        const double decrease = (f - f_new) / std::max(f, 1e-300);
        theta = theta_new;
        cur = std::move(*next);
        r = r_new;
        J = jacobian(obs, cur, P);
        f = f_new;
        lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2 * rho - 1, 3));
        nu = 2;
        accepted = true;
        record(it, lambda);
        if (decrease < opt.relative_tolerance) {
          rep.stop_reason = "converged (objective decrease below " + num(opt.relative_tolerance) + ")";
          it = opt.max_iterations + 1;
        } else if (step.cwiseAbs().maxCoeff() < opt.step_tolerance) {
          rep.stop_reason = "converged (no parameter changed by more than " + num(100 * opt.step_tolerance) + "%)";
          it = opt.max_iterations + 1;
        }
      } else {
        lambda *= nu;
        nu *= 2;
      }
    }
    if (!accepted && it <= opt.max_iterations) {
      rep.stop_reason = "no decrease found (converged or stuck)";
      break;
    }
  }

  // the result: values, standard errors, what the data cannot tell
  const Eigen::MatrixXd A = J.transpose() * J;
  const double dof = std::max<double>(1.0, static_cast<double>(n_res - P));
  const double sigma2 = 2 * f / dof;
  Eigen::VectorXd scale = A.diagonal().cwiseSqrt().cwiseMax(1e-300);
  const Eigen::MatrixXd N = scale.cwiseInverse().asDiagonal() * A * scale.cwiseInverse().asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(N);
  std::vector<bool> flat(P, false);
  std::vector<std::string> notes(P);
  for (int j = 0; j < P; ++j) {
    // a factor of 2 in the parameter moves the markers by less than a micrometre RMS
    const double effect = std::sqrt(A(j, j)) * std::log(2.0) / std::sqrt(static_cast<double>(obs.size()));
    if (effect < 1e-6) {
      flat[j] = true;
      notes[j] = "not identifiable: doubling it moves the markers by " + num(effect * 1e6) +
                 " um RMS; these data do not determine it";
    }
  }
  for (int e = 0; e < P; ++e) {
    if (eig.eigenvalues()[e] > 1e-8) continue;
    std::string names;
    std::vector<int> members;
    for (int j = 0; j < P; ++j)
      if (std::abs(eig.eigenvectors()(j, e)) > 0.3 && !flat[j]) members.push_back(j);
    for (int j : members) names += (names.empty() ? "" : " and ") + std::string(parameter_name(opt.fit[j]));
    for (int j : members) {
      flat[j] = true;
      notes[j] = "not identifiable on its own: only a combination of " + names + " changes the markers";
    }
  }
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(P, P);
  {
    // pseudo-inverse of the scaled normal matrix, flat directions left out
    Eigen::MatrixXd inv = Eigen::MatrixXd::Zero(P, P);
    for (int e = 0; e < P; ++e)
      if (eig.eigenvalues()[e] > 1e-8)
        inv += eig.eigenvectors().col(e) * eig.eigenvectors().col(e).transpose() / eig.eigenvalues()[e];
    cov = sigma2 * scale.cwiseInverse().asDiagonal() * inv * scale.cwiseInverse().asDiagonal();
  }
  for (int j = 0; j < P; ++j) {
    ParameterFit pf;
    pf.parameter = opt.fit[j];
    pf.name = parameter_name(opt.fit[j]);
    pf.field = parameter_field(spec, opt.fit[j]);
    pf.unit = parameter_unit(spec, opt.fit[j]);
    pf.initial = value[j];
    pf.value = std::exp(theta[j]);
    pf.identifiable = !flat[j];
    pf.std_error = flat[j] ? std::numeric_limits<double>::quiet_NaN() : pf.value * std::sqrt(std::max(cov(j, j), 0.0));
    pf.note = notes[j];
    if (pf.identifiable && (theta[j] <= theta_lo[j] + 1e-9 || theta[j] >= theta_hi[j] - 1e-9))
      pf.note = "at the bound " + num(theta[j] <= theta_lo[j] + 1e-9 ? lo[j] : hi[j]) + ": the data ask for a value beyond it";
    rep.parameters.push_back(pf);
  }
  rep.rms_error_before_m = rms(r_before);
  rep.rms_error_after_m = rms(r);
  rep.settle_steps = cur.settle_steps;
  if (cur.settle_speed >= kSettleSpeed)
    rep.warnings.push_back("the robot had not come to rest after " + std::to_string(cur.settle_steps) +
                           " settling steps (still moving at " + num(cur.settle_speed * 1e3) + " mm/s)");
  // per marker and per frame
  for (size_t j = 0; j < column.size(); ++j) {
    if (column[j] < 0) continue;
    MarkerError me;
    me.name = base.markers[j].name;
    double sb = 0, sa = 0;
    for (size_t i = 0; i < obs.size(); ++i)
      if (obs[i].marker == static_cast<int>(j)) {
        sb += r_before.segment<3>(3 * static_cast<Eigen::Index>(i)).squaredNorm();
        sa += r.segment<3>(3 * static_cast<Eigen::Index>(i)).squaredNorm();
        ++me.observations;
      }
    if (me.observations > 0) {
      me.rms_before_m = std::sqrt(sb / me.observations);
      me.rms_after_m = std::sqrt(sa / me.observations);
    }
    rep.markers.push_back(me);
  }
  for (size_t i = 0; i < obs.size();) {
    size_t q = i;
    double sb = 0, sa = 0;
    while (q < obs.size() && obs[q].frame == obs[i].frame) {
      sb += r_before.segment<3>(3 * static_cast<Eigen::Index>(q)).squaredNorm();
      sa += r.segment<3>(3 * static_cast<Eigen::Index>(q)).squaredNorm();
      ++q;
    }
    const double cnt = static_cast<double>(q - i);
    rep.frame_times.push_back(tracking.times[obs[i].frame]);
    rep.frame_rms_before_m.push_back(std::sqrt(sb / cnt));
    rep.frame_rms_after_m.push_back(std::sqrt(sa / cnt));
    i = q;
  }
  rep.seconds = since(t0);
  return rep;
}

RobotSpec apply_calibration(const RobotSpec& spec, const CalibrationReport& report) {
  RobotSpec s = spec;
  for (const ParameterFit& p : report.parameters)
    if (p.identifiable) s = with_parameter(s, p.parameter, p.value);
  return s;
}

Result<MarkerTrajectory> marker_trajectory(const RobotSpec& spec, const TetMesh& mesh, const Eigen::MatrixXd& controls,
                                           const std::vector<ModelParameter>& wrt, int threads) {
  auto compiled = compile_model(spec, mesh);
  if (!compiled) return compiled.error();
  if (controls.cols() != (*compiled)->num_motors())
    return Error::invalid("the controls have " + std::to_string(controls.cols()) + " columns, the robot " +
                          std::to_string((*compiled)->num_motors()) + " motors");
  Eigen::VectorXd values(static_cast<Eigen::Index>(wrt.size()));
  for (size_t j = 0; j < wrt.size(); ++j) values[static_cast<Eigen::Index>(j)] = model_parameter(**compiled, wrt[j]);
  auto s = simulate(**compiled, wrt, values, controls, !wrt.empty(), threads, nullptr);
  if (!s) return s.error();
  MarkerTrajectory out;
  out.markers = std::move(s->markers);
  out.jacobian = std::move(s->jac);
  out.settle_steps = s->settle_steps;
  return out;
}

Result<Eigen::MatrixXd> simulate_markers(const RobotSpec& spec, const TetMesh& mesh, const Eigen::MatrixXd& controls) {
  auto compiled = compile_model(spec, mesh);
  if (!compiled) return compiled.error();
  if (controls.cols() != (*compiled)->num_motors())
    return Error::invalid("the controls have " + std::to_string(controls.cols()) + " columns, the robot " +
                          std::to_string((*compiled)->num_motors()) + " motors");
  auto s = simulate(**compiled, {}, Eigen::VectorXd(), controls, false, 1, nullptr);
  if (!s) return s.error();
  return s->markers;
}

std::vector<MarkerSpec> spread_markers(const TetMesh& mesh) {
  const RowMatrixX3i surface = boundary_triangles(mesh);
  std::vector<int> nodes(surface.data(), surface.data() + surface.size());
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  std::vector<MarkerSpec> out;
  if (nodes.empty()) return out;
  const double ymin = mesh.nodes.col(1).minCoeff(), ymax = mesh.nodes.col(1).maxCoeff();
  const char* sides[] = {"front", "back", "left", "right"};
  const Eigen::Vector2d dirs[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (double fy : {0.35, 0.8})
    for (int d = 0; d < 4; ++d) {
      const double y = ymin + fy * (ymax - ymin);
      int best = nodes[0];
      double score = -1e300;
      for (int n : nodes) {
        const Eigen::RowVector3d p = mesh.nodes.row(n);
        const double s = dirs[d].x() * p.x() + dirs[d].y() * p.z() - 3 * std::abs(p.y() - y);
        if (s > score) score = s, best = n;
      }
      const Eigen::RowVector3d p = mesh.nodes.row(best);
      out.push_back({std::string(sides[d]) + (fy < 0.5 ? "_low" : "_high"), {p.x(), p.y(), p.z()}});
    }
  return out;
}

}  // namespace sinew
