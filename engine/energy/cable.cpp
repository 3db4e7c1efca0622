#include "energy/cable.hpp"

#include <algorithm>
#include <cmath>

namespace sinew {
namespace {


// gradient of L with respect to the point positions (#P by 3) and, if asked,
// its Hessian as per-segment 3x3 blocks (I - d d^T) / |s|
struct LengthDerivatives {
  double length = 0;
  std::vector<Eigen::Vector3d> dL_dp;
  std::vector<Eigen::Matrix3d> segment_hessian;  // segment j couples points j and j+1
};

LengthDerivatives length_derivatives(const Model& model, int cable, const Eigen::VectorXd& x, bool want_hessian) {
  const CableModel& c = model.cables[cable];
  const auto p = cable_point_positions(model, cable, x);
  LengthDerivatives d;
  d.dL_dp.assign(p.size(), Eigen::Vector3d::Zero());
  if (want_hessian) d.segment_hessian.resize(p.size() > 0 ? p.size() - 1 : 0);
  // each segment s = p_{j+1} - p_j counts l(s) = sqrt(|s|^2 + eps^2) - eps: |s| to within
  // eps^2 / (2|s|), and smooth where |s| is not (two points meeting); with r = sqrt(|s|^2 + eps^2)
  //   dl/ds = s / r,   d2l/ds2 = (I - s s^T / r^2) / r
  const double eps2 = c.segment_smoothing * c.segment_smoothing;
  for (size_t j = 0; j + 1 < p.size(); ++j) {
    const Eigen::Vector3d s = p[j + 1] - p[j];
    const double r = std::sqrt(s.squaredNorm() + eps2);
    d.length += r - c.segment_smoothing;
    if (r <= 1e-300) {  // coincident points without smoothing: direction undefined, contributes nothing
      if (want_hessian) d.segment_hessian[j].setZero();
      continue;
    }
    const Eigen::Vector3d dir = s / r;
    d.dL_dp[j + 1] += dir;
    d.dL_dp[j] -= dir;
    if (want_hessian) d.segment_hessian[j] = (Eigen::Matrix3d::Identity() - dir * dir.transpose()) / r;
  }
  return d;
}

// dL/dx scattered to the cable's nodes: (node, 3-vector) pairs accumulated into a 3N vector
void scatter_gradient(const CableModel& c, const std::vector<Eigen::Vector3d>& dL_dp, double scale,
                      Eigen::VectorXd& out) {
  for (size_t j = 0; j < dL_dp.size(); ++j)
    for (int a = 0; a < 3; ++a) out.segment<3>(3 * c.point_nodes[j][a]) += scale * c.point_weights[j][a] * dL_dp[j];
}

// adds  q2 * g g^T + q1 * Hess(L)  (g = dL/dx) to the block matrix
void add_cable_hessian(const CableModel& c, const LengthDerivatives& d, double q1, double q2, BlockMatrix& H) {
  const int P = static_cast<int>(c.point_nodes.size());
  // point-space Hessian (3P x 3P), then pulled back through the barycentric weights
  Eigen::MatrixXd Hp = Eigen::MatrixXd::Zero(3 * P, 3 * P);
  Eigen::VectorXd g(3 * P);
  for (int j = 0; j < P; ++j) g.segment<3>(3 * j) = d.dL_dp[j];
  if (q2 != 0) Hp.noalias() += q2 * g * g.transpose();
  if (q1 != 0) {
    for (int j = 0; j + 1 < P; ++j) {
      const Eigen::Matrix3d& S = d.segment_hessian[j];
      Hp.block<3, 3>(3 * j, 3 * j) += q1 * S;
      Hp.block<3, 3>(3 * (j + 1), 3 * (j + 1)) += q1 * S;
      Hp.block<3, 3>(3 * j, 3 * (j + 1)) -= q1 * S;
      Hp.block<3, 3>(3 * (j + 1), 3 * j) -= q1 * S;
    }
  }
  // node-space: H_nm = sum_{j,k} w_jn w_km Hp_jk. Accumulate into a small dense map over the cable's nodes.
  const int n = static_cast<int>(c.nodes.size());
  auto local = [&](int node) {
    return static_cast<int>(std::lower_bound(c.nodes.begin(), c.nodes.end(), node) - c.nodes.begin());
  };
  Eigen::MatrixXd Hn = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (int j = 0; j < P; ++j)
    for (int a = 0; a < 3; ++a) {
      const int ln = local(c.point_nodes[j][a]);
      const double wa = c.point_weights[j][a];
      if (wa == 0) continue;
      for (int k = 0; k < P; ++k)
        for (int b = 0; b < 3; ++b) {
          const double wb = c.point_weights[k][b];
          if (wb == 0) continue;
          const int lm = local(c.point_nodes[k][b]);
          Hn.block<3, 3>(3 * ln, 3 * lm) += wa * wb * Hp.block<3, 3>(3 * j, 3 * k);
        }
    }
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) H.add(c.nodes[a], c.nodes[b], Hn.block<3, 3>(3 * a, 3 * b));
}

}  // namespace

double cable_length(const Model& model, int cable, const Eigen::VectorXd& x) {
  const auto p = cable_point_positions(model, cable, x);
  double L = 0;
  const double eps = model.cables[cable].segment_smoothing;
  for (size_t j = 0; j + 1 < p.size(); ++j) L += std::sqrt((p[j + 1] - p[j]).squaredNorm() + eps * eps) - eps;
  return L;
}

double cable_deformation(const Model& model, int cable, const Eigen::VectorXd& x, double contraction) {
  return cable_length(model, cable, x) - (model.cables[cable].assembly_length - contraction);
}

double cable_energy(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& contraction,
                    Eigen::VectorXd* grad, BlockMatrix* hess) {
  double energy = 0;
  for (int ci = 0; ci < static_cast<int>(model.cables.size()); ++ci) {
    const CableModel& c = model.cables[ci];
    const LengthDerivatives d = length_derivatives(model, ci, x, hess != nullptr);
    const double gamma = d.length - (c.assembly_length - contraction[ci]);
    energy += c.spring.value(gamma);
    const double q1 = c.spring.first(gamma);
    if (q1 == 0 && c.spring.second(gamma) == 0) continue;  // slack: no force, no stiffness
    if (grad) scatter_gradient(c, d.dL_dp, q1, *grad);
    if (hess) add_cable_hessian(c, d, q1, c.spring.second(gamma), *hess);
  }
  return energy;
}

void cable_gradient_contraction_derivative(const Model& model, const Eigen::VectorXd& x,
                                           const Eigen::VectorXd& contraction, Eigen::MatrixXd& out) {
  // grad = Q'(Gamma) dL/dx and dGamma/du = +1
  out.setZero(x.size(), static_cast<Eigen::Index>(model.cables.size()));
  for (int ci = 0; ci < static_cast<int>(model.cables.size()); ++ci) {
    const CableModel& c = model.cables[ci];
    const LengthDerivatives d = length_derivatives(model, ci, x, false);
    const double gamma = d.length - (c.assembly_length - contraction[ci]);
    const double q2 = c.spring.second(gamma);
    if (q2 == 0) continue;
    Eigen::VectorXd col = Eigen::VectorXd::Zero(x.size());
    scatter_gradient(c, d.dL_dp, q2, col);
    out.col(ci) = col;
  }
}

double cable_tension_energy(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& tension,
                            Eigen::VectorXd* grad, BlockMatrix* hess) {
  double energy = 0;
  for (int ci = 0; ci < static_cast<int>(model.cables.size()); ++ci) {
    const CableModel& c = model.cables[ci];
    const double tau = tension[ci];
    if (tau == 0) continue;
    const LengthDerivatives d = length_derivatives(model, ci, x, hess != nullptr);
    energy += tau * d.length;
    if (grad) scatter_gradient(c, d.dL_dp, tau, *grad);
    if (hess) add_cable_hessian(c, d, tau, 0.0, *hess);
  }
  return energy;
}

void cable_gradient_tension_derivative(const Model& model, const Eigen::VectorXd& x, Eigen::MatrixXd& out) {
  out.setZero(x.size(), static_cast<Eigen::Index>(model.cables.size()));
  for (int ci = 0; ci < static_cast<int>(model.cables.size()); ++ci) {
    const LengthDerivatives d = length_derivatives(model, ci, x, false);
    Eigen::VectorXd col = Eigen::VectorXd::Zero(x.size());
    scatter_gradient(model.cables[ci], d.dL_dp, 1.0, col);
    out.col(ci) = col;
  }
}

namespace {
class CableTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "cable"; }
  bool active(const StepInputs& in) const override { return in.mode == ControlMode::kContraction; }
  double evaluate(const StepInputs& in, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                  bool) const override {
    return cable_energy(*in.model, x, in.cable_values, grad, hess);
  }
  bool add_gradient_control_derivative(const StepInputs& in, const Eigen::VectorXd& x,
                                       Eigen::MatrixXd& out) const override {
    Eigen::MatrixXd d;
    cable_gradient_contraction_derivative(*in.model, x, in.cable_values, d);
    out += d;
    return true;
  }
  // every cable's stiffness scaled by one factor, the value being their mean k: the energy is
  // linear in each stiffness, so d grad / d k = grad / k
  bool add_gradient_parameter_derivative(const StepInputs& in, const Eigen::VectorXd& x, ModelParameter p,
                                         Eigen::VectorXd& out) const override {
    const Model& m = *in.model;
    if (p != ModelParameter::kCableStiffness || m.cables.empty()) return false;
    double mean = 0;
    for (const auto& c : m.cables) mean += c.spring.stiffness / static_cast<double>(m.cables.size());
    if (!(mean > 0)) return false;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
    cable_energy(m, x, in.cable_values, &g, nullptr);
    out += g / mean;
    return true;
  }
};

class CableTensionTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "cable tension"; }
  bool active(const StepInputs& in) const override { return in.mode == ControlMode::kTension; }
  double evaluate(const StepInputs& in, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                  bool) const override {
    return cable_tension_energy(*in.model, x, in.cable_values, grad, hess);
  }
  bool add_gradient_control_derivative(const StepInputs& in, const Eigen::VectorXd& x,
                                       Eigen::MatrixXd& out) const override {
    Eigen::MatrixXd d;
    cable_gradient_tension_derivative(*in.model, x, d);
    out += d;
    return true;
  }
};
}  // namespace

const EnergyTerm& cable_term() {
  static const CableTerm term;
  return term;
}
const EnergyTerm& cable_tension_term() {
  static const CableTensionTerm term;
  return term;
}

}  // namespace sinew
