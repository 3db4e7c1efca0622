#pragma once
// One shape for every energy term of the step problem (IPC Toolkit / PolyFEM
// "forms"): value, gradient and Hessian in x, and the mixed derivatives of its
// gradient with respect to what else the step depends on (the controls and the
// two previous states), which forward sensitivities (paper Eq. 10) need.
// The step problem (sim/step_problem.hpp) sums the registered list and the
// derivative checker (diff/finite_difference.hpp) enumerates it, so a new term
// is one new file plus one line in energy/registry.cpp.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/block_pattern.hpp"
#include "model/model.hpp"
#include "model/parameters.hpp"
#include "spec/gait_spec.hpp"  // ControlMode

namespace sinew {

// everything a term may depend on besides the unknown positions x
struct StepInputs {
  const Model* model = nullptr;
  const Eigen::VectorXd* x_prev = nullptr;           // x^{k-1} (3N); nullptr for a quasi-static solve
  const Eigen::VectorXd* x_prev2 = nullptr;          // x^{k-2} (3N)
  const Eigen::VectorXd* friction_anchor = nullptr;  // friction's reference; nullptr: x_prev
  // positions whose normal forces load the friction; nullptr: the anchor's (lagged, the paper's
  // law). The Coulomb law's dynamic steps load it with the step's own solution (sim/simulator.hpp)
  const Eigen::VectorXd* friction_load = nullptr;
  double slip_scale = 1;  // multiplies the Coulomb law's slip width (the simulator's continuation)
  Eigen::VectorXd cable_values;                      // per cable: u [m] (contraction) or tau [N] (tension)
  ControlMode mode = ControlMode::kContraction;

  bool dynamic() const { return x_prev != nullptr; }
  const Eigen::VectorXd* anchor() const { return friction_anchor ? friction_anchor : x_prev; }
  // friction anchored at x^{k-1} itself (not a separate anchor): it then couples to x^{k-1}
  bool anchor_is_prev() const { return friction_anchor == nullptr && x_prev != nullptr; }
  const Eigen::VectorXd* load() const { return friction_load ? friction_load : anchor(); }
};

class EnergyTerm {
 public:
  virtual ~EnergyTerm() = default;
  virtual const char* name() const = 0;

  // whether the term is part of this step's problem (inertia only in dynamic steps, ...)
  virtual bool active(const StepInputs&) const { return true; }

  // E(x); adds its gradient (3N) and Hessian when given. +inf where undefined (an
  // inverted tet). project_psd asks for a positive semi-definite Hessian approximation
  // (terms that are convex ignore it).
  virtual double evaluate(const StepInputs& in, const Eigen::VectorXd& x, Eigen::VectorXd* grad, BlockMatrix* hess,
                          bool project_psd) const = 0;
  virtual bool has_hessian() const { return true; }  // false for terms linear in x

  // adds d(grad E)/d(cable values): 3N by #cables; returns false if E does not depend on them
  virtual bool add_gradient_control_derivative(const StepInputs&, const Eigen::VectorXd& /*x*/,
                                               Eigen::MatrixXd& /*out*/) const {
    return false;
  }
  // adds d(grad E)_i / d x_i^{k-1} and d x_i^{k-2} per node (dynamic steps only); returns
  // false if E depends on neither. Terms coupling different nodes' previous states would
  // need full blocks: none does.
  virtual bool add_gradient_prev_derivatives(const StepInputs&, const Eigen::VectorXd& /*x*/, NodeBlocks& /*d_prev*/,
                                             NodeBlocks& /*d_prev2*/) const {
    return false;
  }
  // adds d(grad E)_i / d x_i of the positions that load the friction (StepInputs::friction_load)
  // per node; returns false if E does not depend on them. Where that load is the step's own
  // solution, the step's total Jacobian is the Hessian plus these blocks (not symmetric).
  virtual bool add_gradient_load_derivatives(const StepInputs&, const Eigen::VectorXd& /*x*/,
                                             NodeBlocks& /*d_load*/) const {
    return false;
  }
  // adds the part of d(grad E)/d x^{k-1} that couples different nodes (a viscous term on
  // the rate of deformation), symmetric, on the model's pattern; returns false if none
  virtual bool add_gradient_prev_coupling(const StepInputs&, const Eigen::VectorXd& /*x*/, BlockMatrix& /*out*/) const {
    return false;
  }
  // adds d(grad E)/d(parameter) (3N) for calibration; returns false if E does not depend on it.
  // Defined where the parameter is positive (calibration fits log-parameters).
  virtual bool add_gradient_parameter_derivative(const StepInputs&, const Eigen::VectorXd& /*x*/, ModelParameter,
                                                 Eigen::VectorXd& /*out*/) const {
    return false;
  }
};

// every term of the step problem, in summation order (energy/registry.cpp)
const std::vector<const EnergyTerm*>& energy_terms();

}  // namespace sinew
