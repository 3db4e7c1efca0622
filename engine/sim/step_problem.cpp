#include "sim/step_problem.hpp"

#include <cassert>
#include <cmath>
#include <limits>

#include "energy/energy_term.hpp"

namespace sinew {

Eigen::VectorXd cable_values_from_motors(const Model& model, const Eigen::VectorXd& motor_values) {
  assert(motor_values.size() == model.num_motors() && "one control value per motor");
  Eigen::VectorXd c = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.cables.size()));
  for (int m = 0; m < model.num_motors(); ++m)
    for (int ci : model.motors[m].cables) c[ci] = motor_values[m];
  return c;
}

StepInputs StepProblem::inputs() const {
  StepInputs in;
  in.model = model;
  in.x_prev = x_prev;
  in.x_prev2 = x_prev2;
  in.friction_anchor = friction_anchor;
  in.friction_load = friction_load;
  in.slip_scale = slip_scale;
  in.cable_values = cable_values_from_motors(*model, motor_controls);
  in.mode = mode;
  return in;
}

double StepProblem::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                             bool project_psd, double* magnitude) const {
  const StepInputs in = inputs();
  double e = 0;
  if (magnitude) *magnitude = 0;
  for (const EnergyTerm* term : energy_terms()) {
    if (!term->active(in)) continue;
    const double t = term->evaluate(in, x, grad, hess, project_psd);
    e += t;
    if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
    if (magnitude) *magnitude += std::abs(t);
  }
  return e;
}

bool StepProblem::implicit_load() const {
  return model && model->coulomb && model->ground && dynamic() && friction_anchor == nullptr &&
         model->coulomb_friction > 0;
}

NodeBlocks load_derivative(const StepProblem& p, const Eigen::VectorXd& x) {
  const StepInputs in = p.inputs();
  NodeBlocks out(p.model->num_nodes(), Eigen::Matrix3d::Zero());
  bool any = false;
  for (const EnergyTerm* term : energy_terms())
    if (term->active(in)) any = term->add_gradient_load_derivatives(in, x, out) || any;
  if (!any) out.clear();
  return out;
}

StepCouplings step_couplings(const StepProblem& p, const Eigen::VectorXd& x) {
  const Model& m = *p.model;
  const StepInputs in = p.inputs();
  StepCouplings out;
  Eigen::MatrixXd per_cable = Eigen::MatrixXd::Zero(x.size(), static_cast<Eigen::Index>(m.cables.size()));
  out.d_grad_d_prev.assign(m.num_nodes(), Eigen::Matrix3d::Zero());
  out.d_grad_d_prev2.assign(m.num_nodes(), Eigen::Matrix3d::Zero());
  std::shared_ptr<BlockMatrix> coupled;
  for (const EnergyTerm* term : energy_terms()) {
    if (!term->active(in)) continue;
    term->add_gradient_control_derivative(in, x, per_cable);
    if (p.dynamic()) {
      term->add_gradient_prev_derivatives(in, x, out.d_grad_d_prev, out.d_grad_d_prev2);
      if (!coupled) coupled = std::make_shared<BlockMatrix>(m.pattern.get());
      if (term->add_gradient_prev_coupling(in, x, *coupled)) out.d_grad_d_prev_coupled = coupled;
    }
  }
  if (p.implicit_load()) out.d_grad_d_load = load_derivative(p, x);
  // per-cable columns summed into their motor's column (a tendon pair shares one)
  out.d_grad_d_controls.setZero(x.size(), m.num_motors());
  for (int mi = 0; mi < m.num_motors(); ++mi)
    for (int ci : m.motors[mi].cables) out.d_grad_d_controls.col(mi) += per_cable.col(ci);
  return out;
}

}  // namespace sinew

namespace sinew {

Eigen::MatrixXd StepCouplings::prev_product(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd out(X.rows(), X.cols());
  for (size_t i = 0; i < d_grad_d_prev.size(); ++i) out.middleRows<3>(3 * i).noalias() = d_grad_d_prev[i] * X.middleRows<3>(3 * i);
  if (d_grad_d_prev_coupled)
    for (Eigen::Index c = 0; c < X.cols(); ++c) out.col(c) += d_grad_d_prev_coupled->multiply(X.col(c));
  return out;
}

Eigen::VectorXd step_parameter_derivative(const StepProblem& p, const Eigen::VectorXd& x, ModelParameter parameter) {
  const StepInputs in = p.inputs();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(x.size());
  for (const EnergyTerm* term : energy_terms())
    if (term->active(in)) term->add_gradient_parameter_derivative(in, x, parameter, out);
  return out;
}

}  // namespace sinew
