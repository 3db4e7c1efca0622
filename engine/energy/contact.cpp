#include "energy/contact.hpp"

namespace sinew {

Eigen::VectorXd contact_normal_forces(const Model& model, const Eigen::VectorXd& x) {
  Eigen::VectorXd N(model.contact_nodes.size());
  for (size_t k = 0; k < model.contact_nodes.size(); ++k)
    N[k] = model.ground ? model.contact.first(-x[3 * model.contact_nodes[k] + 1]) : 0.0;
  return N;
}

namespace {

// the friction of one contact node against its anchor: u the tangential (x, z) slip since
// the anchor, n the lagged normal force; energy, gradient and Hessian in u
struct NodeFriction {
  double energy = 0;
  Eigen::Vector2d grad = Eigen::Vector2d::Zero();
  Eigen::Matrix2d hess = Eigen::Matrix2d::Zero();
};

NodeFriction node_friction(const Model& m, double n, const Eigen::Vector2d& u, double slip_scale = 1) {
  NodeFriction f;
  if (!m.coulomb) {  // the paper's viscous law: mu n |u|^2
    const double k = 2 * m.friction * n;
    f.energy = m.friction * n * u.squaredNorm();
    f.grad = k * u;
    f.hess = k * Eigen::Matrix2d::Identity();
    return f;
  }
  // smoothed Coulomb (Li et al., "Incremental Potential Contact", 2020, eq. 14-16): mu_c n F(|u|),
  // F(y) = y^2/eps - y^3/(3 eps^2) + eps/3 below eps, y above; F' <= 1, so |force| <= mu_c n
  const double c = m.coulomb_friction * n, eps = m.coulomb_slip * slip_scale, y = u.norm();
  if (y < eps) {
    const double s = 2 / eps - y / (eps * eps);  // F'(y) / y
    f.energy = c * (y * y / eps - y * y * y / (3 * eps * eps) + eps / 3);
    f.grad = c * s * u;
    f.hess = c * s * Eigen::Matrix2d::Identity();
    if (y > 0) f.hess -= (c / (eps * eps * y)) * u * u.transpose();  // (F'' - F'/y) / y^2 = -1 / (eps^2 y)
  } else {
    const Eigen::Vector2d t = u / y;
    f.energy = c * y;
    f.grad = c * t;
    f.hess = (c / y) * (Eigen::Matrix2d::Identity() - t * t.transpose());
  }
  return f;
}

bool has_friction(const Model& m) { return m.coulomb ? m.coulomb_friction > 0 : m.friction > 0; }

}  // namespace

double contact_energy(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd* x_prev,
                      Eigen::VectorXd* grad, BlockMatrix* hess, const Eigen::VectorXd* x_load, double slip_scale) {
  if (!model.ground) return 0;
  double energy = 0;
  const bool friction = x_prev && has_friction(model);
  const Eigen::VectorXd* load = x_load ? x_load : x_prev;
  for (int i : model.contact_nodes) {
    const double y = x[3 * i + 1];
    // normal: Q(-y); d/dy = -Q'(-y); d2/dy2 = Q''(-y)
    energy += model.contact.value(-y);
    if (grad) (*grad)[3 * i + 1] -= model.contact.first(-y);
    Eigen::Matrix3d blk = Eigen::Matrix3d::Zero();
    blk(1, 1) = model.contact.second(-y);
    // friction on the tangential (x, z) slip since the anchor, with the load's normal force
    if (friction) {
      const double n_prev = model.contact.first(-(*load)[3 * i + 1]);
      if (n_prev > 0) {
        const Eigen::Vector2d u(x[3 * i] - (*x_prev)[3 * i], x[3 * i + 2] - (*x_prev)[3 * i + 2]);
        const NodeFriction f = node_friction(model, n_prev, u, slip_scale);
        energy += f.energy;
        if (grad) {
          (*grad)[3 * i] += f.grad[0];
          (*grad)[3 * i + 2] += f.grad[1];
        }
        blk(0, 0) += f.hess(0, 0);
        blk(0, 2) += f.hess(0, 1);
        blk(2, 0) += f.hess(1, 0);
        blk(2, 2) += f.hess(1, 1);
      }
    }
    if (hess && blk.squaredNorm() > 0) hess->add(i, i, blk);
  }
  return energy;
}

void contact_gradient_prev_derivative(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                                      NodeBlocks& out, const Eigen::VectorXd* x_load) {
  out.assign(model.num_nodes(), Eigen::Matrix3d::Zero());
  if (!model.ground || !has_friction(model)) return;
  const Eigen::VectorXd& load = x_load ? *x_load : x_prev;
  for (int i : model.contact_nodes) {
    const double n = model.contact.first(-load[3 * i + 1]);
    if (n <= 0) continue;
    const Eigen::Vector2d u(x[3 * i] - x_prev[3 * i], x[3 * i + 2] - x_prev[3 * i + 2]);
    const NodeFriction f = node_friction(model, n, u);
    // the gradient is f.grad(u) with u = x_t - x_prev_t
    Eigen::Matrix3d& B = out[i];  // rows: gradient component, columns: x_prev component
    B(0, 0) = -f.hess(0, 0);
    B(0, 2) = -f.hess(0, 1);
    B(2, 0) = -f.hess(1, 0);
    B(2, 2) = -f.hess(1, 1);
  }
  if (!x_load) contact_gradient_load_derivative(model, x, x_prev, x_prev, out);
}

void contact_gradient_load_derivative(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                                      const Eigen::VectorXd& x_load, NodeBlocks& out) {
  if (!model.ground || !has_friction(model)) return;
  for (int i : model.contact_nodes) {
    const double y_load = x_load[3 * i + 1];
    const double n = model.contact.first(-y_load);
    if (n <= 0) continue;
    const double dn_dy = -model.contact.second(-y_load);  // dN/dy_load
    const Eigen::Vector2d u(x[3 * i] - x_prev[3 * i], x[3 * i + 2] - x_prev[3 * i + 2]);
    // the friction's gradient is linear in N
    const NodeFriction f = node_friction(model, n, u);
    out[i](0, 1) += dn_dy * f.grad[0] / n;
    out[i](2, 1) += dn_dy * f.grad[1] / n;
  }
}

namespace {
class ContactTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "contact"; }
  bool active(const StepInputs& in) const override { return in.model->ground; }
  double evaluate(const StepInputs& in, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                  bool) const override {
    return contact_energy(*in.model, x, in.anchor(), grad, hess, in.friction_load, in.slip_scale);
  }
  bool add_gradient_prev_derivatives(const StepInputs& in, const Eigen::VectorXd& x, NodeBlocks& d_prev,
                                     NodeBlocks&) const override {
    // friction anchored at x^{k-1} couples to it (and, in the paper's law, so does its load);
    // a separate anchor is a constant
    if (!in.anchor_is_prev()) return false;
    NodeBlocks friction;
    contact_gradient_prev_derivative(*in.model, x, *in.x_prev, friction, in.friction_load);
    for (size_t i = 0; i < friction.size(); ++i) d_prev[i] += friction[i];
    return true;
  }
  bool add_gradient_load_derivatives(const StepInputs& in, const Eigen::VectorXd& x, NodeBlocks& d_load) const override {
    if (!in.friction_load || !in.anchor()) return false;
    contact_gradient_load_derivative(*in.model, x, *in.anchor(), *in.friction_load, d_load);
    return true;
  }
  // the normal penalty and the lagged normal force are linear in the contact stiffness, the
  // friction in its coefficient: each derivative is the matching gradient over the parameter
  bool add_gradient_parameter_derivative(const StepInputs& in, const Eigen::VectorXd& x, ModelParameter p,
                                         Eigen::VectorXd& out) const override {
    const Model& m = *in.model;
    if (p == ModelParameter::kContactStiffness) {
      if (!(m.contact.stiffness > 0)) return false;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
      contact_energy(m, x, in.anchor(), &g, nullptr, in.friction_load);
      out += g / m.contact.stiffness;
      return true;
    }
    if (p == ModelParameter::kFriction) {
      const double mu = m.coulomb ? m.coulomb_friction : m.friction;
      if (!(mu > 0) || !in.anchor()) return false;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size()), g_normal = g;
      contact_energy(m, x, in.anchor(), &g, nullptr, in.friction_load);
      contact_energy(m, x, nullptr, &g_normal, nullptr);
      out += (g - g_normal) / mu;
      return true;
    }
    return false;
  }
};
}  // namespace

const EnergyTerm& contact_term() {
  static const ContactTerm term;
  return term;
}

}  // namespace sinew
