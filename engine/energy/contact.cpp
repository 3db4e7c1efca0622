#include "energy/contact.hpp"

namespace sinew {

Eigen::VectorXd contact_normal_forces(const Model& model, const Eigen::VectorXd& x) {
  Eigen::VectorXd N(model.contact_nodes.size());
  for (size_t k = 0; k < model.contact_nodes.size(); ++k)
    N[k] = model.ground ? model.contact.first(-x[3 * model.contact_nodes[k] + 1]) : 0.0;
  return N;
}

double contact_energy(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd* x_prev,
                      Eigen::VectorXd* grad, BlockMatrix* hess) {
  if (!model.ground) return 0;
  double energy = 0;
  const double mu = model.friction;
  for (int i : model.contact_nodes) {
    const double y = x[3 * i + 1];
    // normal: Q(-y); d/dy = -Q'(-y); d2/dy2 = Q''(-y)
    energy += model.contact.value(-y);
    if (grad) (*grad)[3 * i + 1] -= model.contact.first(-y);
    Eigen::Matrix3d blk = Eigen::Matrix3d::Zero();
    blk(1, 1) = model.contact.second(-y);
    // friction: mu N_prev |t|^2, t the tangential (x, z) displacement since the previous step
    if (x_prev && mu > 0) {
      const double n_prev = model.contact.first(-(*x_prev)[3 * i + 1]);
      if (n_prev > 0) {
        const double dx = x[3 * i] - (*x_prev)[3 * i];
        const double dz = x[3 * i + 2] - (*x_prev)[3 * i + 2];
        energy += mu * n_prev * (dx * dx + dz * dz);
        if (grad) {
          (*grad)[3 * i] += 2 * mu * n_prev * dx;
          (*grad)[3 * i + 2] += 2 * mu * n_prev * dz;
        }
        blk(0, 0) += 2 * mu * n_prev;
        blk(2, 2) += 2 * mu * n_prev;
      }
    }
    if (hess && blk.squaredNorm() > 0) hess->add(i, i, blk);
  }
  return energy;
}

void contact_gradient_prev_derivative(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                                      NodeBlocks& out) {
  out.assign(model.num_nodes(), Eigen::Matrix3d::Zero());
  if (!model.ground || model.friction <= 0) return;
  const double mu = model.friction;
  for (int i : model.contact_nodes) {
    const double y_prev = x_prev[3 * i + 1];
    const double n_prev = model.contact.first(-y_prev);
    const double dn_dyprev = -model.contact.second(-y_prev);  // dN/dy_prev
    const double dx = x[3 * i] - x_prev[3 * i];
    const double dz = x[3 * i + 2] - x_prev[3 * i + 2];
    // grad_x = 2 mu N dx, grad_z = 2 mu N dz
    Eigen::Matrix3d& B = out[i];  // rows: gradient component, columns: x_prev component
    B(0, 0) = -2 * mu * n_prev;
    B(2, 2) = -2 * mu * n_prev;
    B(0, 1) = 2 * mu * dn_dyprev * dx;
    B(2, 1) = 2 * mu * dn_dyprev * dz;
  }
}

namespace {
class ContactTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "contact"; }
  bool active(const StepInputs& in) const override { return in.model->ground; }
  double evaluate(const StepInputs& in, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                  bool) const override {
    return contact_energy(*in.model, x, in.anchor(), grad, hess);
  }
  bool add_gradient_prev_derivatives(const StepInputs& in, const Eigen::VectorXd& x, NodeBlocks& d_prev,
                                     NodeBlocks&) const override {
    // friction anchored at x^{k-1} couples to it; a separate anchor is a constant
    if (!in.anchor_is_prev()) return false;
    NodeBlocks friction;
    contact_gradient_prev_derivative(*in.model, x, *in.x_prev, friction);
    for (size_t i = 0; i < friction.size(); ++i) d_prev[i] += friction[i];
    return true;
  }
};
}  // namespace

const EnergyTerm& contact_term() {
  static const ContactTerm term;
  return term;
}

}  // namespace sinew
