#include "diff/design_sensitivity.hpp"

#include <chrono>
#include <cmath>

#include "energy/cable.hpp"
#include "sim/simulator.hpp"
#include "sim/step_problem.hpp"

namespace sinew {
namespace {

using Clock = std::chrono::steady_clock;

// the cable length's point-space derivatives at positions x: dL/dp_j and the segment blocks
// S_j = d2 l_j / ds_j^2 (segment j joins points j and j + 1), as energy/cable.cpp counts them
struct Length {
  double value = 0;
  std::vector<Eigen::Vector3d> g;
  std::vector<Eigen::Matrix3d> S;
};
Length length_at(const Model& m, int cable, const Eigen::VectorXd& x) {
  const CableModel& c = m.cables[cable];
  const auto p = cable_point_positions(m, cable, x);
  Length d;
  d.g.assign(p.size(), Eigen::Vector3d::Zero());
  d.S.assign(p.size() > 0 ? p.size() - 1 : 0, Eigen::Matrix3d::Zero());
  const double eps2 = c.segment_smoothing * c.segment_smoothing;
  for (size_t j = 0; j + 1 < p.size(); ++j) {
    const Eigen::Vector3d s = p[j + 1] - p[j];
    const double r = std::sqrt(s.squaredNorm() + eps2);
    d.value += r - c.segment_smoothing;
    if (r <= 1e-300) continue;
    const Eigen::Vector3d dir = s / r;
    d.g[j + 1] += dir;
    d.g[j] -= dir;
    d.S[j] = (Eigen::Matrix3d::Identity() - dir * dir.transpose()) / r;
  }
  return d;
}

}  // namespace

void cable_gradient_design_derivative(const Model& m, const CableDesign& design, const Eigen::VectorXd& x,
                                      const Eigen::VectorXd& cable_values, ControlMode mode, Eigen::MatrixXd* d_grad,
                                      Eigen::MatrixXd* d_gamma) {
  const int D = design.num_parameters(), C = static_cast<int>(m.cables.size());
  if (d_grad) d_grad->setZero(x.size(), D);
  if (d_gamma) d_gamma->setZero(C, D);
  const Eigen::VectorXd X = m.rest_positions();
  const bool contraction = mode == ControlMode::kContraction;
  for (int ci = 0; ci < C; ++ci) {
    const CableModel& c = m.cables[ci];
    const int P = static_cast<int>(c.point_nodes.size());
    const Length at_x = length_at(m, ci, x), at_rest = length_at(m, ci, X);
    // E = Q(Gamma), Gamma = L(x; w(d)) - alpha0(d) + u   (contraction);   E = tau L(x; w(d))   (tension)
    double q1 = 0, q2 = 0;
    if (contraction) {
      const double gamma = at_x.value - (c.assembly_length - cable_values[ci]);
      q1 = c.spring.first(gamma);
      q2 = c.spring.second(gamma);
    } else {
      q1 = cable_values[ci];
    }
    Eigen::VectorXd gx;  // dL/dx
    if (d_grad && q2 != 0) {
      gx = Eigen::VectorXd::Zero(x.size());
      for (int j = 0; j < P; ++j)
        for (int a = 0; a < 3; ++a) gx.segment<3>(3 * c.point_nodes[j][a]) += c.point_weights[j][a] * at_x.g[j];
    }
    for (int j = 0; j < P; ++j) {
      const int i = design.point_index[ci][j];
      const CablePointFrame& f = design.points[i];
      for (int cc = 0; cc < 2; ++cc) {
        // dp_j/dd = sum_a G_a x_a at x, and sum_a G_a X_a (= e1 or e2) at rest
        Eigen::Vector3d T = Eigen::Vector3d::Zero(), TX = Eigen::Vector3d::Zero();
        for (int a = 0; a < 3; ++a) {
          T += f.G(a, cc) * x.segment<3>(3 * f.nodes[a]);
          TX += f.G(a, cc) * X.segment<3>(3 * f.nodes[a]);
        }
        const double dL = at_x.g[j].dot(T), dA = at_rest.g[j].dot(TX);
        const double dG = contraction ? dL - dA : dL;
        const int col = 2 * i + cc;
        if (d_gamma) (*d_gamma)(ci, col) = dG;
        if (!d_grad || (q1 == 0 && q2 == 0)) continue;
        // grad E = q1 sum_n (sum_i w_in g_i) e_n:
        //   d/dd = q2 dGamma/dd dL/dx + q1 (sum_a G_a g_j at node a of point j + sum_i w_i (H_ij T) at point i's nodes)
        auto column = d_grad->col(col);
        if (q2 != 0) column += q2 * dG * gx;
        for (int a = 0; a < 3; ++a) column.segment<3>(3 * f.nodes[a]) += q1 * f.G(a, cc) * at_x.g[j];
        auto add_at_point = [&](int pi, const Eigen::Vector3d& v) {
          for (int a = 0; a < 3; ++a) column.segment<3>(3 * c.point_nodes[pi][a]) += q1 * c.point_weights[pi][a] * v;
        };
        Eigen::Vector3d own = Eigen::Vector3d::Zero();
        if (j > 0) {
          own += at_x.S[j - 1] * T;
          add_at_point(j - 1, -(at_x.S[j - 1] * T));
        }
        if (j + 1 < P) {
          own += at_x.S[j] * T;
          add_at_point(j + 1, -(at_x.S[j] * T));
        }
        add_at_point(j, own);
      }
    }
  }
}

Result<DesignRollout> design_rollout(std::shared_ptr<const Model> model, const Eigen::MatrixXd& controls,
                                     const DesignRolloutOptions& o) {
  DesignRollout out;
  out.model = model;
  const Model& m = *model;
  Simulator sim(model);
  sim.options().cancel = o.cancel;
  if (o.newton_tolerance > 0) sim.options().tolerance = o.newton_tolerance;
  const Eigen::VectorXd rest = m.rest_positions();
  out.settling.initial_prev = rest;
  out.settling.states.push_back(rest);
  out.settled = settle(sim, rest, o.settle_steps, o.settle_speed, o.cancel, &out.settling);
  if (out.settled.cancelled) return Error{ErrorCode::kCancelled, "cancelled while the robot settled"};
  if (!succeeded(out.settled.status))
    return Error::solver("settling did not converge at step " + std::to_string(out.settled.steps) + " (" +
                         to_string(out.settled.status) + ")");
  out.settling.controls = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(out.settling.reports.size()), m.num_motors());
  const Eigen::VectorXd& xs = out.settling.states.back();
  RolloutOptions ro;
  if (o.cancel) ro.on_step = [c = o.cancel](int, const StepReport&) { return !c->load(); };
  sim.reset_warm_start();
  out.trajectory = rollout(sim, xs, xs, controls, ro, o.mode);
  if (out.trajectory.cancelled) return Error{ErrorCode::kCancelled, "cancelled during the rollout"};
  if (!out.trajectory.ok())
    return Error::solver("the controls do not simulate with this design: step " +
                         std::to_string(out.trajectory.failed_step) + " did not converge");
  return out;
}

Result<DesignJacobians> design_trajectory_sensitivities(const DesignRollout& dr, const CableDesign& design,
                                                        const ControlParameterization* param,
                                                        const DesignSensitivityOptions& o) {
  const auto t0 = Clock::now();
  const Model& m = *dr.model;
  const Trajectory& tr = dr.trajectory;
  const int K = tr.steps(), n = m.num_dofs(), C = static_cast<int>(m.cables.size());
  const int P = param ? param->num_parameters() : 0, D = design.num_parameters(), W = P + D;
  if (param && K != param->steps())
    return Error::invalid("trajectory has " + std::to_string(K) + " steps, the parameterization " +
                          std::to_string(param->steps()));
  const ControlMode mode = tr.mode;

  // the design's direct term of one step: d(grad E_cables)/dd at x_k with the step's cable values
  auto design_direct = [&](const StepProblem& p, const Eigen::VectorXd& xk) {
    Eigen::MatrixXd Dd;
    const StepInputs in = p.inputs();
    cable_gradient_design_derivative(m, design, xk, in.cable_values, in.mode, &Dd, nullptr);
    return Dd;
  };

  DesignJacobians out;
  // 1. the settling (design columns only; its controls are zero and not parameters)
  Eigen::MatrixXd XS = Eigen::MatrixXd::Zero(n, D);
  const int S = dr.settling.steps();
  if (S > 0 && D > 0) {
    RecurrenceInputs a;
    a.columns = D;
    a.direct = [&](int, const StepProblem& p, const Eigen::VectorXd& xk, const StepCouplings&) {
      return design_direct(p, xk);
    };
    a.on_state = [&](int k, const Eigen::MatrixXd& X) {
      if (k == S) XS = X;
    };
    if (auto st = solve_sensitivity_recurrence(m, dr.settling, a, o.sensitivity); !st) return st.error();
  }
  out.settled = Eigen::MatrixXd::Zero(n, W);
  out.settled.rightCols(D) = XS;
  const Eigen::VectorXd com_weights = m.node_mass / m.node_mass.sum();
  const Eigen::VectorXd up_weights = up_vector_weights(m);
  out.settled_com = Eigen::MatrixXd::Zero(3, W);
  for (int i = 0; i < m.num_nodes(); ++i) out.settled_com += com_weights[i] * out.settled.middleRows<3>(3 * i);

  // 2. the gait from the settled state
  TrajectoryJacobians& J = out.trajectory;
  J.com.resize(K);
  J.gamma.resize(K);
  J.heading.resize(K);
  J.up.resize(K);
  RecurrenceInputs b;
  b.columns = W;
  b.X0 = out.settled;
  b.X_prev = out.settled;  // x_{-1} = x_0 = the settled state
  b.direct = [&](int k, const StepProblem& p, const Eigen::VectorXd& xk, const StepCouplings& c) -> Eigen::MatrixXd {
    Eigen::MatrixXd Dk(n, W);
    if (P > 0) Dk.leftCols(P) = c.d_grad_d_controls * param->jacobian(k);
    if (D > 0) Dk.rightCols(D) = design_direct(p, xk);
    return Dk;
  };
  b.on_state = [&](int k, const Eigen::MatrixXd& Xk) {
    const Eigen::VectorXd& xk = tr.states[k];
    Eigen::MatrixXd dcom = Eigen::MatrixXd::Zero(3, W), dup = Eigen::MatrixXd::Zero(3, W);
    for (int i = 0; i < m.num_nodes(); ++i) {
      dcom += com_weights[i] * Xk.middleRows<3>(3 * i);
      dup += up_weights[i] * Xk.middleRows<3>(3 * i);
    }
    Eigen::MatrixXd length_gradients;
    cable_gradient_tension_derivative(m, xk, length_gradients);
    Eigen::MatrixXd dgamma = length_gradients.transpose() * Xk;  // dL/dx X
    if (P > 0 && mode == ControlMode::kContraction) {
      const Eigen::MatrixXd& Sk = param->jacobian(k);
      for (int ci = 0; ci < C; ++ci)
        if (m.cables[ci].motor >= 0) dgamma.row(ci).head(P) += Sk.row(m.cables[ci].motor);  // Gamma = L - alpha0 + u
    }
    if (D > 0) {
      Eigen::MatrixXd direct_gamma;
      const StepProblem p = step_problem(m, tr, k);
      cable_gradient_design_derivative(m, design, xk, p.inputs().cable_values, mode, nullptr, &direct_gamma);
      dgamma.rightCols(D) += direct_gamma;
    }
    J.com[k - 1] = std::move(dcom);
    J.up[k - 1] = std::move(dup);
    J.gamma[k - 1] = std::move(dgamma);
    J.heading[k - 1] = heading_angle_gradient(m, xk).transpose() * Xk;
    if (o.on_state) o.on_state(k, Xk);
  };
  RecurrenceStats stats;
  if (auto st = solve_sensitivity_recurrence(m, tr, b, o.sensitivity, &stats); !st) return st.error();
  J.factorization_seconds = stats.factorization_seconds;
  J.factorizations = stats.factorizations;
  J.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace sinew
