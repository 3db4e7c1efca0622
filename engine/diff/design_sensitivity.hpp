#pragma once
// Trajectory derivatives with respect to cable attachment points (model/cable_design.hpp), from
// the same recurrence as the controls' (diff/sensitivity.hpp) and calibration's parameters:
//   A_k X_k = -(D_k + C1_k X_{k-1} + C2_k X_{k-2}),
// with D_k = d(grad Phi_k)/dd, the mixed derivative of the cable energy, which depends on d
// through the points' barycentric weights and through the rest length alpha0(d).
// The gait starts from the settled state, which depends on d too: the settling (from the rest
// shape, which does not, under zero controls) is differentiated first, and its last X is the
// gait's X_0 = X_{-1} (as calibration/calibrate.cpp does for model parameters).
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "control/parameterization.hpp"
#include "diff/sensitivity.hpp"
#include "model/cable_design.hpp"
#include "model/model.hpp"
#include "sim/rollout.hpp"
#include "spec/gait_spec.hpp"

namespace sinew {

// d(grad E_cables)/dd at x (3N by design.num_parameters()) for the model the design was applied
// to (apply_cable_design), with per-cable values u (contraction) or tau (tension); and, if asked,
// the direct dGamma/dd at fixed x (#cables by num_parameters): dL/dd - dalpha0/dd (contraction) or
// dL/dd (tension)
void cable_gradient_design_derivative(const Model& model, const CableDesign& design, const Eigen::VectorXd& x,
                                      const Eigen::VectorXd& cable_values, ControlMode mode, Eigen::MatrixXd* d_grad,
                                      Eigen::MatrixXd* d_gamma = nullptr);

// settling from the rest shape under zero controls, then the controls from the settled state at
// rest (x_{-1} = x_0), as the optimizer simulates a gait
struct DesignRollout {
  std::shared_ptr<const Model> model;  // the designed model
  Trajectory settling, trajectory;
  SettleResult settled;
};
struct DesignRolloutOptions {
  int settle_steps = 400;          // at most
  double settle_speed = 1e-4;      // stop when slower [m/s]; 0: exactly settle_steps steps (finite differences)
  double newton_tolerance = -1;    // < 0: the model's
  ControlMode mode = ControlMode::kContraction;
  const std::atomic<bool>* cancel = nullptr;
};
// a failed settling or rollout is an error; `model` already has the design applied
Result<DesignRollout> design_rollout(std::shared_ptr<const Model> model, const Eigen::MatrixXd& controls,
                                     const DesignRolloutOptions& options = {});

// the Jacobians over [controls z (param's, may be null: none); design d] of a design rollout
struct DesignJacobians {
  TrajectoryJacobians trajectory;  // per gait step, P + D columns
  Eigen::MatrixXd settled;         // d x_settled / d(z, d), 3N by P + D (the control columns zero)
  Eigen::MatrixXd settled_com;     // d COM(x_settled) / d(z, d), 3 by P + D
};
struct DesignSensitivityOptions {
  SensitivityOptions sensitivity;
  // called with each gait step's X_k (3N by P + D), from the worker that solved it
  std::function<void(int k, const Eigen::MatrixXd& X)> on_state;
};
Result<DesignJacobians> design_trajectory_sensitivities(const DesignRollout& rollout, const CableDesign& design,
                                                        const ControlParameterization* param,
                                                        const DesignSensitivityOptions& options = {});

}  // namespace sinew
