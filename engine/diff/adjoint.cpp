#include "diff/adjoint.hpp"

#include "sim/step_jacobian.hpp"
#include "sim/cholesky.hpp"
#include "sim/step_problem.hpp"

namespace sinew {

Result<Eigen::VectorXd> adjoint_gradient(const std::shared_ptr<const Model>& model_ptr, const Trajectory& tr,
                                         const ControlParameterization& param, const ObjectivePartials& partials) {
  const Model& m = *model_ptr;
  const int K = tr.steps(), n = m.num_dofs(), N = m.num_nodes();
  if (!tr.ok()) return Error::solver("the adjoint needs a complete trajectory");
  if (K != param.steps()) return Error::invalid("trajectory and parameterization disagree on the number of steps");
  BlockMatrix H(m.pattern.get());
  SparseCholesky chol(*m.pattern);
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(param.num_parameters());
  // lambda_{k+1}, lambda_{k+2} and the couplings of those steps to their previous states
  Eigen::VectorXd lam1 = Eigen::VectorXd::Zero(n), lam2 = Eigen::VectorXd::Zero(n);
  NodeBlocks c1_next(N, Eigen::Matrix3d::Zero()), c2_next2(N, Eigen::Matrix3d::Zero());
  NodeBlocks c2_next(N, Eigen::Matrix3d::Zero());
  Eigen::VectorXd d_state, d_controls;
  for (int k = K; k >= 1; --k) {
    const StepProblem p = step_problem(m, tr, k);
    const Eigen::VectorXd& xk = tr.states[k];
    H.set_zero();
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    p.evaluate(xk, &g, &H);
    if (!chol.factorize(H, m.pinned))
      return Error::solver("the exact Hessian of step " + std::to_string(k) + " is not positive definite");
    const StepCouplings c = step_couplings(p, xk);
    d_state.setZero(n);
    d_controls.setZero(m.num_motors());
    partials.at_step(k, d_state, d_controls);
    // rhs = -(dO/dx_k + C1_{k+1}^T lambda_{k+1} + C2_{k+2}^T lambda_{k+2})
    Eigen::VectorXd rhs = -d_state;
    for (int i = 0; i < N; ++i) {
      rhs.segment<3>(3 * i) -= c1_next[i].transpose() * lam1.segment<3>(3 * i);
      rhs.segment<3>(3 * i) -= c2_next2[i].transpose() * lam2.segment<3>(3 * i);
    }
    if (!m.pinned.empty())
      for (int d = 0; d < n; ++d)
        if (m.pinned[d]) rhs[d] = 0;
    // A_k^T lambda = rhs (A_k = H_k plus the Coulomb law's load columns)
    const Eigen::VectorXd lam = StepJacobian(m, chol, c.d_grad_d_load).solve_transpose(rhs);
    // dO/dz += S_k^T (dO/du_k + B_k^T lambda_k)
    const Eigen::VectorXd du = d_controls + c.d_grad_d_controls.transpose() * lam;
    grad.noalias() += param.jacobian(k).transpose() * du;
    // shift: step k becomes "k+1" for step k-1
    lam2 = lam1;
    lam1 = lam;
    c2_next2 = c2_next;  // C2 of step k+1 couples to x_{k-1}: used two steps later
    c1_next = c.d_grad_d_prev;
    c2_next = c.d_grad_d_prev2;
  }
  return grad;
}

}  // namespace sinew
