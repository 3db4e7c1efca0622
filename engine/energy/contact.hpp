#pragma once
// Ground contact (paper II-C) on the plane y = 0, for every contact node i:
//   E_i = Q(-y_i) + mu * N_i^{k-1} * ((x_i - x_i^{k-1})^2 + (z_i - z_i^{k-1})^2)
// with N^{k-1} = Q'(-y^{k-1}) the normal force magnitude at the previous step (the paper's
// viscous law), or, with ground.friction_model "coulomb", a smoothed Coulomb law with that
// normal force N_i^* (Li et al., Incremental Potential Contact, 2020):
//   E_i = Q(-y_i) + mu_c N_i^* F(|t_i|),  t_i = (x_i - x_i^{k-1}, z_i - z_i^{k-1}),
//   F(y) = y^2/eps - y^3/(3 eps^2) + eps/3 for y < eps, y beyond (eps = slip speed * h),
// whose force never exceeds mu_c N and holds a body still where gravity's pull is smaller.
// N^* = Q'(-y^*) comes from the positions StepInputs::load(): the previous step's in the
// paper's law, and in the Coulomb law's dynamic steps the step's own solution (the simulator
// iterates the load to its fixed point, as IPC's lagged iterations do). Lagging it one step
// makes a sliding body spin up: each node keeps the load it had before the body turned, so
// the friction's front-heavy load moves sideways by the turn and feeds it (issue 28,
// tests/engine/sim/coulomb_test.cpp).
// An incline is modelled by rotating gravity, so the plane stays y = 0.
#include <Eigen/Core>

#include "energy/energy_term.hpp"
#include "model/block_pattern.hpp"
#include "model/model.hpp"

namespace sinew {

// normal force magnitude per contact node at positions x [N]
Eigen::VectorXd contact_normal_forces(const Model& model, const Eigen::VectorXd& x);

// normal penalty plus friction anchored at x_prev (nullptr: no friction term), loaded by the
// normal forces at x_load (nullptr: at x_prev); slip_scale widens the Coulomb law's eps (the
// simulator's continuation; the derivatives below are at 1)
double contact_energy(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd* x_prev,
                      Eigen::VectorXd* grad, BlockMatrix* hess, const Eigen::VectorXd* x_load = nullptr,
                      double slip_scale = 1);

// d(grad E_contact)/d x_prev as one 3x3 block per node (zero for non-contact nodes);
// with x_load nullptr (the load is x_prev's) it includes the dependence of N^{k-1} on y^{k-1}
void contact_gradient_prev_derivative(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                                      NodeBlocks& out, const Eigen::VectorXd* x_load = nullptr);

// d(grad E_contact)/d x_load per node: only the y column (N^* depends on y^* alone) of the
// friction rows; added to out
void contact_gradient_load_derivative(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                                      const Eigen::VectorXd& x_load, NodeBlocks& out);

// the term of the step problem (energy_term.hpp); friction is anchored at StepInputs::anchor()
const EnergyTerm& contact_term();

}  // namespace sinew
