#include "diff/design_check.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "control/parameterization.hpp"
#include "diff/design_sensitivity.hpp"
#include "energy/cable.hpp"

namespace sinew {

DesignEnergyCheck check_design_energy_derivatives(const Model& base, const DesignEnergyCheckOptions& o) {
  DesignEnergyCheck out;
  const CableDesign design = cable_design(base);
  const int D = design.num_parameters(), C = static_cast<int>(base.cables.size());
  if (D == 0) return out;
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  Eigen::VectorXd d(D);
  for (int i = 0; i < D; ++i) d[i] = o.offset * unit(rng);
  Eigen::VectorXd x = base.rest_positions();
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += 2e-4 * unit(rng);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(C, o.mode == ControlMode::kContraction ? o.stretch : 0.3);
  const auto m = apply_cable_design(base, design, d);
  Eigen::MatrixXd Dg, Dgamma;
  cable_gradient_design_derivative(*m, design, x, u, o.mode, &Dg, &Dgamma);
  auto gradient = [&](const Eigen::VectorXd& dd) {
    const auto mm = apply_cable_design(base, design, dd);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
    if (o.mode == ControlMode::kContraction) cable_energy(*mm, x, u, &g, nullptr);
    else cable_tension_energy(*mm, x, u, &g, nullptr);
    Eigen::VectorXd gam(C);
    for (int c = 0; c < C; ++c)
      gam[c] = o.mode == ControlMode::kContraction ? cable_deformation(*mm, c, x, u[c]) : cable_length(*mm, c, x);
    return std::make_pair(g, gam);
  };
  double e2 = 0, r2 = 0, ge2 = 0, gr2 = 0;
  const int stride = std::max(1, D / std::max(1, std::min(D, o.max_columns)));
  for (int col = 0; col < D; col += stride) {
    Eigen::VectorXd dp = d, dm = d;
    dp[col] += o.eps;
    dm[col] -= o.eps;
    const auto [gp, gamp] = gradient(dp);
    const auto [gm, gamm] = gradient(dm);
    const Eigen::VectorXd fd = (gp - gm) / (2 * o.eps), fdg = (gamp - gamm) / (2 * o.eps);
    e2 += (Dg.col(col) - fd).squaredNorm();
    r2 += fd.squaredNorm();
    ge2 += (Dgamma.col(col) - fdg).squaredNorm();
    gr2 += fdg.squaredNorm();
    ++out.columns;
  }
  out.gradient_error = std::sqrt(e2 / std::max(r2, 1e-300));
  out.gamma_error = std::sqrt(ge2 / std::max(gr2, 1e-300));
  return out;
}

Result<std::vector<DesignTrajectoryCheck>> check_design_trajectory_sensitivities(
    const std::shared_ptr<const Model>& model, const DesignTrajectoryCheckOptions& o) {
  const CableDesign design = cable_design(*model);
  const int D = design.num_parameters(), C = static_cast<int>(model->cables.size());
  if (D == 0) return Error::invalid("the robot has no cable points to design");
  const ControlParameterization param(*model, o.timing, false);
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> pick(0.002, 0.008);
  Eigen::VectorXd z(param.num_parameters());
  for (int p = 0; p < z.size(); ++p) z[p] = std::clamp(pick(rng), param.lower_bounds()[p], param.upper_bounds()[p]);
  const Eigen::MatrixXd controls = param.controls(z);

  DesignRolloutOptions ro;
  ro.newton_tolerance = o.newton_tolerance;
  auto base = design_rollout(model, controls, ro);
  if (!base) return base.error();
  const int K = base->trajectory.steps();
  std::vector<Eigen::MatrixXd> X(K + 1);
  DesignSensitivityOptions so;
  so.sensitivity.threads = o.threads;
  so.on_state = [&](int k, const Eigen::MatrixXd& Xk) { X[k] = Xk; };
  auto jac = design_trajectory_sensitivities(*base, design, nullptr, so);
  if (!jac) return jac.error();
  X[0] = jac->settled;

  // the perturbed rollouts settle for exactly as many steps as the base one
  DesignRolloutOptions fo = ro;
  fo.settle_steps = base->settling.steps();
  fo.settle_speed = 0;
  std::vector<Eigen::VectorXd> directions;
  std::vector<int> columns;
  const int n = std::max(1, std::min(D, o.max_columns));
  for (int i = 0; i < n; ++i) {
    const int col = static_cast<int>((static_cast<long>(i) * D) / n);
    directions.push_back(Eigen::VectorXd::Unit(D, col));
    columns.push_back(col);
  }
  {
    std::normal_distribution<double> g(0, 1);
    Eigen::VectorXd v(D);
    for (int i = 0; i < D; ++i) v[i] = g(rng);
    directions.push_back(v / v.norm());
    columns.push_back(-1);
  }
  std::vector<DesignTrajectoryCheck> out;
  for (size_t q = 0; q < directions.size(); ++q) {
    const Eigen::VectorXd& v = directions[q];
    auto plus = design_rollout(apply_cable_design(*model, design, o.eps * v), controls, fo);
    auto minus = design_rollout(apply_cable_design(*model, design, -o.eps * v), controls, fo);
    if (!plus || !minus) return Error::solver("a perturbed rollout did not simulate; try a smaller eps");
    double s2 = 0, sr = 0, c2 = 0, cr = 0, g2 = 0, gr = 0;
    for (int k = 0; k <= K; ++k) {
      const Eigen::VectorXd& xp = k == 0 ? plus->settling.states.back() : plus->trajectory.states[k];
      const Eigen::VectorXd& xm = k == 0 ? minus->settling.states.back() : minus->trajectory.states[k];
      const Eigen::VectorXd fd = (xp - xm) / (2 * o.eps), an = X[k] * v;
      s2 += (an - fd).squaredNorm();
      sr += fd.squaredNorm();
      const Eigen::Vector3d fdc = (center_of_mass(*plus->model, xp) - center_of_mass(*minus->model, xm)) / (2 * o.eps);
      const Eigen::Vector3d anc = (k == 0 ? jac->settled_com : jac->trajectory.com[k - 1]) * v;
      c2 += (anc - fdc).squaredNorm();
      cr += fdc.squaredNorm();
      if (k == 0) continue;
      const Eigen::VectorXd u = controls.row(k - 1).transpose();
      Eigen::VectorXd fdg(C);
      for (int c = 0; c < C; ++c) {
        const int mo = model->cables[c].motor;
        const double uc = mo >= 0 ? u[mo] : 0.0;
        fdg[c] = (cable_deformation(*plus->model, c, xp, uc) - cable_deformation(*minus->model, c, xm, uc)) / (2 * o.eps);
      }
      g2 += (jac->trajectory.gamma[k - 1] * v - fdg).squaredNorm();
      gr += fdg.squaredNorm();
    }
    out.push_back({columns[q], std::sqrt(s2 / std::max(sr, 1e-300)), std::sqrt(c2 / std::max(cr, 1e-300)),
                   std::sqrt(g2 / std::max(gr, 1e-300))});
  }
  return out;
}

}  // namespace sinew
