#include "energy/inertia.hpp"

namespace sinew {
namespace {
// d(node mass)/d(parameter) per node, or false if the masses do not depend on it
bool mass_derivative(const Model& m, ModelParameter p, Eigen::VectorXd& dm) {
  if (p == ModelParameter::kDensity) {
    dm = m.node_volume;
    return true;
  }
  if (p == ModelParameter::kMotorMass && !m.motor_nodes.empty()) {
    dm = Eigen::VectorXd::Zero(m.num_nodes());
    for (int n : m.motor_nodes) dm[n] = 1.0 / static_cast<double>(m.motor_nodes.size());
    return true;
  }
  return false;
}
}  // namespace

double inertia_energy(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                      const Eigen::VectorXd& x_prev2, Eigen::VectorXd* grad, BlockMatrix* hess) {
  const double inv_h2 = 1.0 / (model.time_step * model.time_step);
  double energy = 0;
  for (int i = 0; i < model.num_nodes(); ++i) {
    const double m = model.node_mass[i];
    const Eigen::Vector3d d = x.segment<3>(3 * i) - 2 * x_prev.segment<3>(3 * i) + x_prev2.segment<3>(3 * i);
    energy += 0.5 * m * inv_h2 * d.squaredNorm();
    if (grad) grad->segment<3>(3 * i) += m * inv_h2 * d;
    if (hess) hess->add(i, i, m * inv_h2 * Eigen::Matrix3d::Identity());
  }
  return energy;
}

void inertia_gradient_prev_derivatives(const Model& model, NodeBlocks& d_prev, NodeBlocks& d_prev2) {
  const double inv_h2 = 1.0 / (model.time_step * model.time_step);
  d_prev.resize(model.num_nodes());
  d_prev2.resize(model.num_nodes());
  for (int i = 0; i < model.num_nodes(); ++i) {
    d_prev[i] = -2 * model.node_mass[i] * inv_h2 * Eigen::Matrix3d::Identity();
    d_prev2[i] = model.node_mass[i] * inv_h2 * Eigen::Matrix3d::Identity();
  }
}

double gravity_energy(const Model& model, const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
  double energy = 0;
  for (int i = 0; i < model.num_nodes(); ++i) {
    energy -= model.node_mass[i] * model.gravity.dot(x.segment<3>(3 * i));
    if (grad) grad->segment<3>(3 * i) -= model.node_mass[i] * model.gravity;
  }
  return energy;
}

namespace {
class InertiaTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "inertia"; }
  bool active(const StepInputs& in) const override { return in.dynamic(); }
  double evaluate(const StepInputs& in, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                  bool) const override {
    return inertia_energy(*in.model, x, *in.x_prev, *in.x_prev2, grad, hess);
  }
  bool add_gradient_prev_derivatives(const StepInputs& in, const Eigen::VectorXd&, NodeBlocks& d_prev,
                                     NodeBlocks& d_prev2) const override {
    NodeBlocks a, b;
    inertia_gradient_prev_derivatives(*in.model, a, b);
    for (size_t i = 0; i < a.size(); ++i) {
      d_prev[i] += a[i];
      d_prev2[i] += b[i];
    }
    return true;
  }
  bool add_gradient_parameter_derivative(const StepInputs& in, const Eigen::VectorXd& x, ModelParameter p,
                                         Eigen::VectorXd& out) const override {
    const Model& m = *in.model;
    Eigen::VectorXd dm;
    if (!mass_derivative(m, p, dm)) return false;
    const double inv_h2 = 1.0 / (m.time_step * m.time_step);
    for (int i = 0; i < m.num_nodes(); ++i)
      out.segment<3>(3 * i) +=
          dm[i] * inv_h2 * (x.segment<3>(3 * i) - 2 * in.x_prev->segment<3>(3 * i) + in.x_prev2->segment<3>(3 * i));
    return true;
  }
};

class GravityTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "gravity"; }
  bool has_hessian() const override { return false; }
  double evaluate(const StepInputs& in, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix*,
                  bool) const override {
    return gravity_energy(*in.model, x, grad);
  }
  bool add_gradient_parameter_derivative(const StepInputs& in, const Eigen::VectorXd&, ModelParameter p,
                                         Eigen::VectorXd& out) const override {
    const Model& m = *in.model;
    Eigen::VectorXd dm;
    if (!mass_derivative(m, p, dm)) return false;
    for (int i = 0; i < m.num_nodes(); ++i) out.segment<3>(3 * i) -= dm[i] * m.gravity;
    return true;
  }
};
}  // namespace

const EnergyTerm& inertia_term() {
  static const InertiaTerm term;
  return term;
}
const EnergyTerm& gravity_term() {
  static const GravityTerm term;
  return term;
}

}  // namespace sinew
