#include "energy/damping.hpp"

namespace sinew {
namespace {

// shape-function gradients of tet t: dF/dx_n = e_a b_n^T (rows of the rest-shape inverse,
// b_0 = -(b_1 + b_2 + b_3))
Eigen::Matrix<double, 4, 3> shape_gradients(const Model& m, int t) {
  const Eigen::Matrix3d& B = m.rest_shape_inverse[t];
  Eigen::Matrix<double, 4, 3> b;
  b.row(1) = B.row(0);
  b.row(2) = B.row(1);
  b.row(3) = B.row(2);
  b.row(0) = -(B.row(0) + B.row(1) + B.row(2));
  return b;
}

// Hessian block (n, k) of one tet, per unit eta V / h:  (b_n . b_k) I + b_k b_n^T
Eigen::Matrix3d unit_block(const Eigen::Matrix<double, 4, 3>& b, int n, int k) {
  return b.row(n).dot(b.row(k)) * Eigen::Matrix3d::Identity() + b.row(k).transpose() * b.row(n);
}

}  // namespace

double damping_energy(const Model& m, const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev, Eigen::VectorXd* grad,
                      BlockMatrix* hess) {
  if (!(m.damping > 0)) return 0;
  double energy = 0;
  const double c = m.damping / m.time_step;
  for (int t = 0; t < static_cast<int>(m.mesh.tets.rows()); ++t) {
    const auto tet = m.mesh.tets.row(t);
    const Eigen::Matrix<double, 4, 3> b = shape_gradients(m, t);
    const double w = c * m.rest_volume[t];
    Eigen::Matrix3d dF = Eigen::Matrix3d::Zero();
    for (int n = 0; n < 4; ++n)
      dF += (x.segment<3>(3 * tet[n]) - x_prev.segment<3>(3 * tet[n])) * b.row(n);
    const Eigen::Matrix3d S = 0.5 * (dF + dF.transpose());
    energy += w * S.squaredNorm();
    if (grad)
      for (int n = 0; n < 4; ++n) grad->segment<3>(3 * tet[n]) += 2 * w * S * b.row(n).transpose();
    if (hess)
      for (int n = 0; n < 4; ++n)
        for (int k = n; k < 4; ++k) {
          const int i = tet[n], j = tet[k];
          const Eigen::Matrix3d blk = w * unit_block(b, n, k);
          if (i <= j) hess->add(i, j, blk);
          else hess->add(j, i, blk.transpose());
        }
  }
  return energy;
}

namespace {
class DampingTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "damping"; }
  bool active(const StepInputs& in) const override { return in.dynamic() && in.model->damping > 0; }
  double evaluate(const StepInputs& in, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                  bool) const override {
    return damping_energy(*in.model, x, *in.x_prev, grad, hess);
  }
  // grad is H_d (x - x^{k-1}): its derivative in x^{k-1} is -H_d, coupling the nodes of each tet
  bool add_gradient_prev_coupling(const StepInputs& in, const Eigen::VectorXd& x, BlockMatrix& out) const override {
    BlockMatrix h(in.model->pattern.get());
    damping_energy(*in.model, x, *in.x_prev, nullptr, &h);
    for (size_t k = 0; k < out.values().size(); ++k) out.values()[k] -= h.values()[k];
    return true;
  }
  // linear in eta
  bool add_gradient_parameter_derivative(const StepInputs& in, const Eigen::VectorXd& x, ModelParameter p,
                                         Eigen::VectorXd& out) const override {
    if (p != ModelParameter::kDamping) return false;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
    damping_energy(*in.model, x, *in.x_prev, &g, nullptr);
    out += g / in.model->damping;
    return true;
  }
};
}  // namespace

const EnergyTerm& damping_term() {
  static const DampingTerm term;
  return term;
}

}  // namespace sinew
