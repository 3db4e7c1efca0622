#pragma once
// The function one implicit Euler step minimizes (the paper's Eq. 4 as an
// optimization, after its reference [16]):
//   Phi(x) = E_FEM(x) + E_cables(x, u) + E_contact(x; x^{k-1}) + E_gravity(x)
//            + 1/(2h^2) (x - 2x^{k-1} + x^{k-2})^T M (x - 2x^{k-1} + x^{k-2})
// Its gradient is -g_k (g = f - M a) and its Hessian is -dg_k/dx_k. The mixed
// derivatives of grad Phi with respect to the controls and the two previous
// states are what forward sensitivity analysis (paper Eq. 10) needs.
// Without previous states the same function is the quasi-static problem.
#include <memory>

#include <Eigen/Core>

#include "energy/energy_term.hpp"
#include "model/block_pattern.hpp"
#include "model/model.hpp"
#include "spec/gait_spec.hpp"  // ControlMode

namespace sinew {

// per-cable values of per-motor controls (a tendon pair shares its motor's value)
Eigen::VectorXd cable_values_from_motors(const Model& model, const Eigen::VectorXd& motor_values);

struct StepProblem {
  const Model* model = nullptr;
  const Eigen::VectorXd* x_prev = nullptr;   // x^{k-1} (3N); nullptr for quasi-static
  const Eigen::VectorXd* x_prev2 = nullptr;  // x^{k-2} (3N)
  const Eigen::VectorXd* friction_anchor = nullptr;  // friction's x^{k-1}; defaults to x_prev
  // the positions whose normal forces load the friction; nullptr: the anchor's (StepInputs)
  const Eigen::VectorXd* friction_load = nullptr;
  // multiplies the Coulomb law's slip width eps: above 1 only inside the simulator's
  // continuation for a hard step (Simulator::implicit_load_step); the step's solution is at 1
  double slip_scale = 1;
  Eigen::VectorXd motor_controls;            // #motors, meaning set by mode
  ControlMode mode = ControlMode::kContraction;

  bool dynamic() const { return x_prev != nullptr; }
  const Eigen::VectorXd* anchor() const { return friction_anchor ? friction_anchor : x_prev; }
  // whether the friction's normal load is the step's own solution: the Coulomb law's dynamic
  // steps (the simulator iterates the load to its fixed point; step_problem(trajectory, k)
  // points it at x_k). The step's equation is then grad Phi(x; load = x) = 0, whose Jacobian
  // is the Hessian plus StepCouplings::d_grad_d_load.
  bool implicit_load() const;
  // what the energy terms see (controls mapped to cables)
  StepInputs inputs() const;

  // Phi(x), the sum of the active registered energy terms (energy/registry.cpp); adds
  // grad Phi and its Hessian when given (outputs must be zeroed by the caller).
  // +inf when a tet is inverted.
  // magnitude, if given, gets the sum of the terms' absolute values: the scale of Phi's
  // round-off (the terms cancel, so Phi itself can be far smaller than its error)
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess, bool project_psd = false,
                  double* magnitude = nullptr) const;
};

// couplings of grad Phi at x to the step's inputs
struct StepCouplings {
  Eigen::MatrixXd d_grad_d_controls;  // 3N by #motors: d(grad Phi)/d(motor controls)
  NodeBlocks d_grad_d_prev;           // per node: d(grad Phi)_i / d x_i^{k-1} (inertia + friction)
  NodeBlocks d_grad_d_prev2;          // per node: d(grad Phi)_i / d x_i^{k-2} (inertia)
  // the part of d(grad Phi)/d x^{k-1} coupling different nodes (damping), if any term has one
  std::shared_ptr<const BlockMatrix> d_grad_d_prev_coupled;
  // per node: d(grad Phi)_i / d x_i through the friction's normal load, where the load is the
  // solution itself (StepProblem::implicit_load); empty otherwise
  NodeBlocks d_grad_d_load;
  // (d grad Phi / d x^{k-1}) X for X with 3N rows
  Eigen::MatrixXd prev_product(const Eigen::MatrixXd& X) const;
};
StepCouplings step_couplings(const StepProblem& problem, const Eigen::VectorXd& x);

// d(grad Phi)_i / d x_i through the friction's normal load at x (StepCouplings::d_grad_d_load);
// empty where no term depends on the load
NodeBlocks load_derivative(const StepProblem& problem, const Eigen::VectorXd& x);

// d(grad Phi)/d(parameter) at x (3N): what calibration's sensitivities need
Eigen::VectorXd step_parameter_derivative(const StepProblem& problem, const Eigen::VectorXd& x, ModelParameter parameter);

}  // namespace sinew
