#include "diff/trajectory_check.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "diff/sensitivity.hpp"
#include "sim/rollout.hpp"

namespace sinew {

Result<std::vector<ParameterCheck>> check_trajectory_sensitivities(const std::shared_ptr<const Model>& model,
                                                                   const TrajectoryCheckOptions& o) {
  Simulator sim(model);
  sim.options().tolerance = o.newton_tolerance;
  const SettleResult rest = settle(sim, model->rest_positions());
  if (!succeeded(rest.status)) return Error::solver("the robot does not settle under gravity");
  const ControlParameterization param(*model, o.timing, o.symmetric);
  std::mt19937 rng(o.seed);
  const bool tension = o.mode == ControlMode::kTension;
  std::uniform_real_distribution<double> pick(tension ? 0.05 : 0.002, tension ? 0.4 : 0.008);
  Eigen::VectorXd z(param.num_parameters());
  for (int p = 0; p < z.size(); ++p)
    z[p] = tension ? pick(rng) : std::clamp(pick(rng), param.lower_bounds()[p], param.upper_bounds()[p]);
  auto run = [&](const Eigen::VectorXd& q) { return rollout(sim, rest.x, rest.x, param.controls(q), {}, o.mode); };

  const Trajectory base = run(z);
  if (!base.ok()) return Error::solver("the base rollout did not converge at step " + std::to_string(base.failed_step));
  std::vector<Eigen::MatrixXd> X(base.steps() + 1);
  SensitivityOptions so;
  so.threads = o.threads;
  so.on_state = [&](int k, const Eigen::MatrixXd& Xk) { X[k] = Xk; };
  auto jac = trajectory_sensitivities(model, base, param, so);
  if (!jac) return jac.error();

  std::vector<ParameterCheck> out;
  const int P = param.num_parameters(), stride = std::max(1, P / std::max(1, std::min(P, o.max_parameters)));
  for (int p = 0; p < P; p += stride) {
    std::vector<Trajectory> t;
    for (double f : {1.0, -1.0, 2.0, -2.0}) {
      Eigen::VectorXd zq = z;
      zq[p] += f * o.eps;
      t.push_back(run(zq));
      if (!t.back().ok()) return Error::solver("a perturbed rollout did not converge; try a smaller eps");
    }
    auto d4 = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& c,
                  const Eigen::VectorXd& d) -> Eigen::VectorXd { return (8.0 * (a - b) - (c - d)) / (12 * o.eps); };
    double diff2 = 0, ref2 = 0, cdiff2 = 0, cref2 = 0;
    for (int k = 1; k <= base.steps(); ++k) {
      const Eigen::VectorXd fd = d4(t[0].states[k], t[1].states[k], t[2].states[k], t[3].states[k]);
      diff2 += (X[k].col(p) - fd).squaredNorm();
      ref2 += fd.squaredNorm();
      auto com = [&](int i) -> Eigen::VectorXd { return center_of_mass(*model, t[i].states[k]); };
      const Eigen::VectorXd fdc = d4(com(0), com(1), com(2), com(3));
      cdiff2 += (jac->com[k - 1].col(p) - fdc).squaredNorm();
      cref2 += fdc.squaredNorm();
    }
    out.push_back({p, std::sqrt(diff2 / std::max(ref2, 1e-300)), std::sqrt(cdiff2 / std::max(cref2, 1e-300))});
  }
  return out;
}

}  // namespace sinew
