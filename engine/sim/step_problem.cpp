#include "sim/step_problem.hpp"

#include <cassert>
#include <cmath>
#include <limits>

#include "energy/cable.hpp"
#include "energy/contact.hpp"
#include "energy/elastic.hpp"
#include "energy/inertia.hpp"

namespace sinew {

Eigen::VectorXd cable_values_from_motors(const Model& model, const Eigen::VectorXd& motor_values) {
  assert(motor_values.size() == model.num_motors() && "one control value per motor");
  Eigen::VectorXd c = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.cables.size()));
  for (int m = 0; m < model.num_motors(); ++m)
    for (int ci : model.motors[m].cables) c[ci] = motor_values[m];
  return c;
}

double StepProblem::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                             bool project_psd) const {
  const Model& m = *model;
  double e = elastic_energy(m, x, grad, hess, project_psd);
  if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd cable_values = cable_values_from_motors(m, motor_controls);
  if (mode == ControlMode::kContraction) e += cable_energy(m, x, cable_values, grad, hess);
  else e += cable_tension_energy(m, x, cable_values, grad, hess);
  e += contact_energy(m, x, anchor(), grad, hess);
  e += gravity_energy(m, x, grad);
  if (dynamic()) e += inertia_energy(m, x, *x_prev, *x_prev2, grad, hess);
  return e;
}

StepCouplings step_couplings(const StepProblem& p, const Eigen::VectorXd& x) {
  const Model& m = *p.model;
  StepCouplings out;
  // controls: per-cable columns summed into their motor's column
  Eigen::MatrixXd per_cable;
  const Eigen::VectorXd cable_values = cable_values_from_motors(m, p.motor_controls);
  if (p.mode == ControlMode::kContraction) cable_gradient_contraction_derivative(m, x, cable_values, per_cable);
  else cable_gradient_tension_derivative(m, x, per_cable);
  out.d_grad_d_controls.setZero(x.size(), m.num_motors());
  for (int mi = 0; mi < m.num_motors(); ++mi)
    for (int ci : m.motors[mi].cables) out.d_grad_d_controls.col(mi) += per_cable.col(ci);

  out.d_grad_d_prev.assign(m.num_nodes(), Eigen::Matrix3d::Zero());
  out.d_grad_d_prev2.assign(m.num_nodes(), Eigen::Matrix3d::Zero());
  if (p.dynamic()) {
    inertia_gradient_prev_derivatives(m, out.d_grad_d_prev, out.d_grad_d_prev2);
    if (!p.friction_anchor) {  // friction anchored at x^{k-1} couples to it too
      NodeBlocks friction;
      contact_gradient_prev_derivative(m, x, *p.x_prev, friction);
      for (int i = 0; i < m.num_nodes(); ++i) out.d_grad_d_prev[i] += friction[i];
    }
  }
  return out;
}

}  // namespace sinew
