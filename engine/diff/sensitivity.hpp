#pragma once
// Forward sensitivity analysis of whole trajectories (paper III-A, Eqs. 8-11).
// Every step satisfies grad Phi_k(x_k; x_{k-1}, x_{k-2}, u_k) = 0, so
//   A_k X_k = -(B_k S_k + C1_k X_{k-1} + C2_k X_{k-2}),   X_k = dx_k/dz,
// with A_k the exact Hessian of the step at x_k (= -dg_k/dx_k), B_k = d grad/du_k,
// C1_k, C2_k the couplings to the two previous states (inertia, friction) and
// S_k = du_k/dz from the control parameterization. X_0 = X_{-1} = 0: the
// initial state does not depend on z. All parameter columns are solved at once
// against one factorization of A_k per step.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "control/parameterization.hpp"
#include "model/model.hpp"
#include "sim/rollout.hpp"
#include "sim/step_problem.hpp"

namespace sinew {

struct TrajectoryJacobians {
  std::vector<Eigen::MatrixXd> com;    // per step k = 1..K (index k-1): d COM_k / dz, 3 by #parameters
  std::vector<Eigen::MatrixXd> gamma;  // per step: d Gamma_k / dz, #cables by #parameters
  std::vector<Eigen::RowVectorXd> heading;  // per step: d psi_k / dz (heading_angle, model.hpp), 1 by #parameters
  std::vector<Eigen::MatrixXd> up;     // per step: d u_k / dz (up_vector, model.hpp), 3 by #parameters
  double seconds = 0;                  // wall time of the whole pass
  double factorization_seconds = 0;    // Hessian assembly and factorization, summed over workers
  int factorizations = 0;              // exact Hessians factorized (one per step)
};

struct SensitivityOptions {
  int threads = 2;  // workers factorizing steps concurrently (the recurrence itself is sequential)
  // called with each X_k = dx_k/dz (3N by #parameters) in step order, if set
  std::function<void(int step, const Eigen::MatrixXd& X)> on_state;
  // checked before every step: when it becomes true the pass returns a kCancelled error
  const std::atomic<bool>* cancel = nullptr;
};

// The recurrence itself, for any set of columns z (controls, model parameters):
//   A_k X_k = -(D_k + C1_k X_{k-1} + C2_k X_{k-2}),  X_0, X_{-1} given (zero if empty),
// with D_k = d(grad Phi_k)/dz through the step's direct dependence on z.
struct RecurrenceInputs {
  int columns = 0;
  // D_k (3N by columns); called from the workers, concurrently for different steps
  std::function<Eigen::MatrixXd(int k, const StepProblem&, const Eigen::VectorXd& x_k, const StepCouplings&)> direct;
  Eigen::MatrixXd X0, X_prev;  // dx_0/dz, dx_{-1}/dz
  // called with each solved X_k from the worker that solved it (steps of different workers concurrently)
  std::function<void(int k, const Eigen::MatrixXd& X)> on_state;
};
struct RecurrenceStats {
  double factorization_seconds = 0;
  int factorizations = 0;
};
Status solve_sensitivity_recurrence(const Model& model, const Trajectory& trajectory, const RecurrenceInputs& inputs,
                                    const SensitivityOptions& options = {}, RecurrenceStats* stats = nullptr);

// requires a complete trajectory (every step converged) produced with the same
// model and controls = param.controls(z)
Result<TrajectoryJacobians> trajectory_sensitivities(const std::shared_ptr<const Model>& model,
                                                     const Trajectory& trajectory,
                                                     const ControlParameterization& param,
                                                     const SensitivityOptions& options = {});

}  // namespace sinew
