#include "sim/step_jacobian.hpp"

namespace sinew {

StepJacobian::StepJacobian(const Model& m, const SparseCholesky& cholesky, const NodeBlocks& d_load)
    : cholesky_(cholesky) {
  if (d_load.empty()) return;
  const int n = m.num_dofs();
  std::vector<Eigen::Vector3d> columns;
  for (int i = 0; i < m.num_nodes(); ++i) {
    const int y = 3 * i + 1;
    if (m.is_pinned(y)) continue;  // a pinned y never moves: its column acts on nothing
    Eigen::Vector3d c = d_load[i].col(1);
    for (int a = 0; a < 3; ++a)
      if (m.is_pinned(3 * i + a)) c[a] = 0;  // pinned rows of A are the identity's
    if (c.squaredNorm() == 0) continue;
    rows_.push_back(y);
    columns.push_back(c);
  }
  const int K = rank();
  if (K == 0) return;
  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(n, K);
  for (int k = 0; k < K; ++k) U.block<3, 1>(rows_[k] - 1, k) = columns[k];
  W_ = cholesky_.solve(U);
  Eigen::MatrixXd C = Eigen::MatrixXd::Identity(K, K);
  for (int k = 0; k < K; ++k) C.row(k) += W_.row(rows_[k]);
  capacitance_.compute(C);
}

Eigen::MatrixXd StepJacobian::solve(const Eigen::MatrixXd& rhs) const {
  Eigen::MatrixXd Y = cholesky_.solve(rhs);
  if (rows_.empty()) return Y;
  Eigen::MatrixXd VtY(rank(), Y.cols());
  for (int k = 0; k < rank(); ++k) VtY.row(k) = Y.row(rows_[k]);
  Y.noalias() -= W_ * capacitance_.solve(VtY);
  return Y;
}

Eigen::VectorXd StepJacobian::solve_transpose(const Eigen::VectorXd& rhs) const {
  if (rows_.empty()) return cholesky_.solve(rhs);
  const Eigen::VectorXd q = capacitance_.transpose().solve(W_.transpose() * rhs);
  Eigen::VectorXd r = rhs;
  for (int k = 0; k < rank(); ++k) r[rows_[k]] -= q[k];
  return cholesky_.solve(r);
}

}  // namespace sinew
