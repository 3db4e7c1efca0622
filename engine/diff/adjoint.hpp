#pragma once
// Adjoint gradient of a trajectory objective (paper reference [2]): for
// O(x_1..x_K, u(z)) subject to grad Phi_k(x_k; x_{k-1}, x_{k-2}, u_k) = 0,
//   dO/dz = dO/dz|_direct + sum_k S_k^T B_k^T lambda_k,
// with the adjoint states from the backward recurrence
//   A_k lambda_k = -(dO/dx_k + C1_{k+1}^T lambda_{k+1} + C2_{k+2}^T lambda_{k+2}).
// One solve per step for the whole gradient, whatever the number of parameters:
// the alternative to forward sensitivities for gradient-only methods (L-BFGS).
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "control/parameterization.hpp"
#include "model/model.hpp"
#include "sim/rollout.hpp"

namespace sinew {

// the objective's partial derivatives at step k (1-based): dO/dx_k (3N) and the
// direct dO/du_k (#motors), for a fixed trajectory
struct ObjectivePartials {
  std::function<void(int step, Eigen::VectorXd& d_state, Eigen::VectorXd& d_controls)> at_step;
};

Result<Eigen::VectorXd> adjoint_gradient(const std::shared_ptr<const Model>& model, const Trajectory& trajectory,
                                         const ControlParameterization& param, const ObjectivePartials& partials);

}  // namespace sinew
