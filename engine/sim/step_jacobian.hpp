#pragma once
// The Jacobian of one step's equation at its solution, what the sensitivity recurrence and the
// adjoint solve with: A = H + L, the step's Hessian H plus, where the friction's normal load is
// the solution itself (the Coulomb law, StepProblem::implicit_load), L = d(grad Phi)/d(load)
// (StepCouplings::d_grad_d_load). L has one nonzero column per loaded node (N depends on y
// alone), so it is U V^T with K columns, K the nodes in contact, and A is solved with the
// factor of H by the Woodbury identity:
//   A^-1 R   = Y - W C^-1 (V^T Y),         Y = H^-1 R, W = H^-1 U, C = I + V^T W (K by K)
//   A^-T r   = H^-1 (r - V C^-T (W^T r))   (H symmetric)
// K more solves with H per step, once for all right-hand sides. Without a load, A = H.
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "model/block_pattern.hpp"
#include "model/model.hpp"
#include "sim/cholesky.hpp"

namespace sinew {

class StepJacobian {
 public:
  // cholesky: a factor of H (kept by reference: it must outlive this); d_load: empty for A = H
  StepJacobian(const Model& model, const SparseCholesky& cholesky, const NodeBlocks& d_load);

  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;             // A^-1 rhs
  Eigen::VectorXd solve_transpose(const Eigen::VectorXd& rhs) const;   // A^-T rhs
  int rank() const { return static_cast<int>(rows_.size()); }          // K

 private:
  const SparseCholesky& cholesky_;
  std::vector<int> rows_;        // per loaded node: the DOF of its y (V's unit columns)
  Eigen::MatrixXd W_;            // H^-1 U (3N by K)
  Eigen::PartialPivLU<Eigen::MatrixXd> capacitance_;  // C = I + V^T W
};

}  // namespace sinew
