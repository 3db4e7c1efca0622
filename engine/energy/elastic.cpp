#include "energy/elastic.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace sinew {

double neo_hookean_density(const Eigen::Matrix3d& F, double mu, double lambda) {
  const double J = F.determinant();
  if (!(J > 0)) return std::numeric_limits<double>::infinity();
  const double lnJ = std::log(J);
  return 0.5 * mu * (F.squaredNorm() - 3.0) - mu * lnJ + 0.5 * lambda * lnJ * lnJ;
}

Eigen::Matrix3d neo_hookean_stress(const Eigen::Matrix3d& F, double mu, double lambda) {
  // P = mu F + (lambda ln J - mu) F^-T
  const double J = F.determinant();
  const Eigen::Matrix3d FinvT = F.inverse().transpose();
  return mu * F + (lambda * std::log(J) - mu) * FinvT;
}

Eigen::Matrix<double, 9, 9> neo_hookean_tangent(const Eigen::Matrix3d& F, double mu, double lambda) {
  // dP = mu dF + (mu - lambda ln J) G dF^T G + lambda tr(F^-1 dF) G,   G = F^-T
  // entry [(i,j),(l,k)] = mu delta + (mu - lambda ln J) G_ik G_lj + lambda G_ij G_lk
  const double J = F.determinant();
  const Eigen::Matrix3d G = F.inverse().transpose();
  const double c = mu - lambda * std::log(J);
  Eigen::Matrix<double, 9, 9> C;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          C(3 * j + i, 3 * k + l) = c * G(i, k) * G(l, j) + lambda * G(i, j) * G(l, k);
  C.diagonal().array() += mu;
  return C;
}

Eigen::Matrix3d deformation_gradient(const Model& model, int t, const Eigen::VectorXd& x) {
  const auto tet = model.mesh.tets.row(t);
  const Eigen::Vector3d x0 = x.segment<3>(3 * tet[0]);
  Eigen::Matrix3d Ds;
  for (int c = 0; c < 3; ++c) Ds.col(c) = x.segment<3>(3 * tet[c + 1]) - x0;
  return Ds * model.rest_shape_inverse[t];
}

Eigen::VectorXd node_green_strain(const Model& model, const Eigen::VectorXd& x) {
  const int N = model.num_nodes();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(N), count = Eigen::VectorXd::Zero(N);
  for (Eigen::Index t = 0; t < model.mesh.tets.rows(); ++t) {
    const Eigen::Matrix3d F = deformation_gradient(model, static_cast<int>(t), x);
    const double e = 0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity()).norm();
    for (int c = 0; c < 4; ++c) {
      sum[model.mesh.tets(t, c)] += e;
      count[model.mesh.tets(t, c)] += 1;
    }
  }
  return sum.cwiseQuotient(count.cwiseMax(1.0));
}

double min_volume_ratio(const Model& model, const Eigen::VectorXd& x) {
  double m = std::numeric_limits<double>::infinity();
  for (int t = 0; t < static_cast<int>(model.mesh.tets.rows()); ++t)
    m = std::min(m, deformation_gradient(model, t, x).determinant());
  return m;
}

namespace {
double elastic_energy_with(const Model& model, double mu, double lambda, const Eigen::VectorXd& x,
                           Eigen::VectorXd* grad, BlockMatrix* hess, bool project_psd) {
  double energy = 0;
  const int T = static_cast<int>(model.mesh.tets.rows());
  for (int t = 0; t < T; ++t) {
    const auto tet = model.mesh.tets.row(t);
    const Eigen::Matrix3d& B = model.rest_shape_inverse[t];
    const double V = model.rest_volume[t];
    const Eigen::Matrix3d F = deformation_gradient(model, t, x);
    const double J = F.determinant();
    if (!(J > 0) || !std::isfinite(J)) return std::numeric_limits<double>::infinity();
    energy += V * neo_hookean_density(F, mu, lambda);
    if (!grad && !hess) continue;

    // dF/dx_n = e_a b_n^T with b_n the rows of B (n = 1..3) and b_0 = -(b_1 + b_2 + b_3)
    Eigen::Matrix<double, 4, 3> b;
    b.row(1) = B.row(0);
    b.row(2) = B.row(1);
    b.row(3) = B.row(2);
    b.row(0) = -(B.row(0) + B.row(1) + B.row(2));

    if (grad) {
      // dE/dx_n = V P b_n
      const Eigen::Matrix3d P = neo_hookean_stress(F, mu, lambda);
      for (int n = 0; n < 4; ++n) grad->segment<3>(3 * tet[n]) += V * P * b.row(n).transpose();
    }
    if (hess) {
      Eigen::Matrix<double, 9, 9> C = neo_hookean_tangent(F, mu, lambda);
      if (project_psd) {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(C);
        Eigen::Matrix<double, 9, 1> ev = eig.eigenvalues().cwiseMax(0.0);
        C = eig.eigenvectors() * ev.asDiagonal() * eig.eigenvectors().transpose();
      }
      // D: 9 x 12 with column (n, a) = vec(e_a b_n^T); vec column-major: entry (a, c) at 3c + a
      Eigen::Matrix<double, 9, 12> D = Eigen::Matrix<double, 9, 12>::Zero();
      for (int n = 0; n < 4; ++n)
        for (int a = 0; a < 3; ++a)
          for (int c = 0; c < 3; ++c) D(3 * c + a, 3 * n + a) = b(n, c);
      const Eigen::Matrix<double, 12, 12> K = V * D.transpose() * C * D;
      for (int n = 0; n < 4; ++n)
        for (int m = n; m < 4; ++m) {
          const int i = tet[n], j = tet[m];
          const Eigen::Matrix3d blk = K.block<3, 3>(3 * n, 3 * m);
          if (i <= j) hess->add(i, j, blk);
          else hess->add(j, i, blk.transpose());
        }
    }
  }
  return energy;
}
}  // namespace

double elastic_energy(const Model& model, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                      bool project_psd) {
  return elastic_energy_with(model, model.mu, model.lambda, x, grad, hess, project_psd);
}

namespace {
class ElasticTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "elastic"; }
  double evaluate(const StepInputs& in, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                  bool project_psd) const override {
    return elastic_energy(*in.model, x, grad, hess, project_psd);
  }
  // the gradient is linear in (mu, lambda): its derivative is the gradient at (dmu/dp, dlambda/dp)
  bool add_gradient_parameter_derivative(const StepInputs& in, const Eigen::VectorXd& x, ModelParameter p,
                                         Eigen::VectorXd& out) const override {
    const Model& m = *in.model;
    const double E = m.youngs_modulus, nu = m.poisson_ratio;
    double dmu = 0, dlambda = 0;
    if (p == ModelParameter::kYoungsModulus) {
      dmu = 1 / (2 * (1 + nu));
      dlambda = nu / ((1 + nu) * (1 - 2 * nu));
    } else if (p == ModelParameter::kPoissonRatio) {
      dmu = -E / (2 * (1 + nu) * (1 + nu));
      const double d = (1 + nu) * (1 - 2 * nu);
      dlambda = E * (1 + 2 * nu * nu) / (d * d);
    } else {
      return false;
    }
    elastic_energy_with(m, dmu, dlambda, x, &out, nullptr, false);
    return true;
  }
};
}  // namespace

const EnergyTerm& elastic_term() {
  static const ElasticTerm term;
  return term;
}

}  // namespace sinew
