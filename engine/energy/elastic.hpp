#pragma once
// Compressible neo-Hookean elasticity on linear tets (paper Eq. 1):
//   Psi(F) = mu/2 (tr(F^T F) - 3) - mu ln J + lambda/2 (ln J)^2,  J = det F
//   E_FEM(x) = sum_t  V_t Psi(F_t),  F_t = Ds(x) Dm^-1
#include <Eigen/Core>

#include "energy/energy_term.hpp"
#include "model/block_pattern.hpp"
#include "model/model.hpp"

namespace sinew {

// first Piola-Kirchhoff stress P = dPsi/dF [Pa]
Eigen::Matrix3d neo_hookean_stress(const Eigen::Matrix3d& F, double mu, double lambda);
// energy density Psi [J/m^3]; +inf for J <= 0
double neo_hookean_density(const Eigen::Matrix3d& F, double mu, double lambda);
// dP/dF as a 9x9 matrix on column-major vec(F)
Eigen::Matrix<double, 9, 9> neo_hookean_tangent(const Eigen::Matrix3d& F, double mu, double lambda);

// deformation gradient of tet t at positions x (3N)
Eigen::Matrix3d deformation_gradient(const Model& model, int tet, const Eigen::VectorXd& x);
// Green strain magnitude |E|_F = |(F^T F - I) / 2|_F per node at positions x: the mean over
// the tets around it (the editor colours the body with it)
Eigen::VectorXd node_green_strain(const Model& model, const Eigen::VectorXd& x);

// E_FEM at x; adds its gradient (3N) and Hessian when given. Returns +inf if any
// tet is inverted or flat (J <= 0), which Newton's line search rejects.
// project_psd clamps each element's tangent to be positive semi-definite (used
// only as a fallback when the exact Hessian is not positive definite).
double elastic_energy(const Model& model, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                      bool project_psd = false);

// smallest J = det F over all tets (inversion check, strain display)
double min_volume_ratio(const Model& model, const Eigen::VectorXd& x);

// the term of the step problem (energy_term.hpp)
const EnergyTerm& elastic_term();

}  // namespace sinew
