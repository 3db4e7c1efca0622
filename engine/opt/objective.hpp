#pragma once
// The gait objective as a list of terms, each a sum over the steps k = 1..K of a
// trajectory (paper Eqs. 5 and 13):
//   com:   (w_com |r_xz - rbar_xz|^2 + w_height r_y^2) / L^2,  r = COM_k - target_k  (L the body length:
//          scale-free), rbar = 0 ("com_offset": "fixed", the paper's) or the mean horizontal r over the
//          horizon ("free": the path's shape and speed count, not where along it the robot stands)
//   heading: w_heading (psi_k - psi^_k)^2  (the body facing along the target path; 0 in the paper)
//   slack: w_slack sum_c Q(eps - Gamma_kc)   (the slack-eating regularizer)
// Each term gives its value, its Gauss-Newton gradient and Hessian from the
// forward sensitivities, and its partial derivatives for the adjoint gradient;
// the optimizer's strategies (Gauss-Newton, L-BFGS) only sum the list. A new
// term is one class in objective.cpp and one line in objective_terms().
#include <string>
#include <vector>

#include <Eigen/Core>

#include "diff/sensitivity.hpp"
#include "model/model.hpp"
#include "opt/gait.hpp"
#include "opt/report.hpp"
#include "sim/rollout.hpp"

namespace sinew {

struct ObjectiveInputs {
  const Model& model;
  const Trajectory& trajectory;                  // complete: every step converged
  const std::vector<Eigen::Vector3d>& targets;   // COM target per step k (index k-1)
  const GaitSettings& gait;
  Eigen::Vector3d com_offset = Eigen::Vector3d::Zero();  // rbar: com_offset(...) below
};

// rbar of the COM term: zero, or with "com_offset": "free" the mean horizontal COM error
// (x, z) over the trajectory's steps (height 0)
Eigen::Vector3d com_offset(const Model& model, const Trajectory& trajectory, const std::vector<Eigen::Vector3d>& targets,
                           const GaitSettings& gait);

class ObjectiveTerm {
 public:
  virtual ~ObjectiveTerm() = default;
  virtual const char* name() const = 0;
  virtual bool active(const GaitSettings&) const { return true; }
  // the term's value at step k (1-based)
  virtual double value(const ObjectiveInputs& in, int k) const = 0;
  // adds dO_k/dz to grad and its (generalized) Gauss-Newton Hessian to H
  virtual void add_gauss_newton(const ObjectiveInputs& in, int k, const TrajectoryJacobians& jac,
                                Eigen::VectorXd& grad, Eigen::MatrixXd& H) const = 0;
  // after every step's add_gauss_newton: the part of the Gauss-Newton Hessian that couples
  // the steps (a term of the mean over the horizon, as the free COM offset)
  virtual void finish_gauss_newton(const ObjectiveInputs&, const TrajectoryJacobians&, Eigen::VectorXd&,
                                   Eigen::MatrixXd&) const {}
  // adds dO_k/dx_k (3N) and the direct dO_k/du_k (#motors), for the adjoint gradient
  virtual void add_partials(const ObjectiveInputs& in, int k, Eigen::VectorXd& d_state,
                            Eigen::VectorXd& d_controls) const = 0;
};

// every objective term, in reporting order
const std::vector<const ObjectiveTerm*>& objective_terms();

struct ObjectiveValue {
  double total = 0;
  std::vector<ObjectiveTermValue> terms;  // the active terms, in objective_terms() order
  double com = 0, slack = 0;              // the "com" and "slack" terms (0 when inactive)
  double term(const std::string& name) const;
};

// the objective of a trajectory (+inf total if the rollout failed)
ObjectiveValue evaluate_objective(const Model& model, const Trajectory& trajectory,
                                  const std::vector<Eigen::Vector3d>& targets, const GaitSettings& gait);

// its gradient dO/dz and Gauss-Newton Hessian from the trajectory Jacobians
void objective_derivatives(const Model& model, const Trajectory& trajectory, const TrajectoryJacobians& jac,
                           const std::vector<Eigen::Vector3d>& targets, const GaitSettings& gait,
                           Eigen::VectorXd& gradient, Eigen::MatrixXd& gauss_newton_hessian);

// the same gradient by the adjoint method (one backward pass, any number of parameters)
Result<Eigen::VectorXd> objective_adjoint_gradient(const std::shared_ptr<const Model>& model, const Trajectory& trajectory,
                                                   const ControlParameterization& param,
                                                   const std::vector<Eigen::Vector3d>& targets, const GaitSettings& gait);

}  // namespace sinew
