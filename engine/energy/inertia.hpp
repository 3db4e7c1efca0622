#pragma once
// Implicit Euler inertia and gravity.
// Inertia (paper II-D): h^2/2 a^T M a with a = (x - 2 x^{k-1} + x^{k-2}) / h^2,
// i.e. 1/(2h^2) sum_i m_i |x_i - 2 x_i^{k-1} + x_i^{k-2}|^2. Minimizing
// E + this term gives Newton's second law g = f - M a = 0 (Eq. 4).
// Gravity: -sum_i m_i g . x_i.
#include <Eigen/Core>

#include "energy/energy_term.hpp"
#include "model/block_pattern.hpp"
#include "model/model.hpp"

namespace sinew {

double inertia_energy(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                      const Eigen::VectorXd& x_prev2, Eigen::VectorXd* grad, BlockMatrix* hess);

// d(grad inertia)/d x_prev = -2 m_i/h^2 I and d/d x_prev2 = m_i/h^2 I, per node
void inertia_gradient_prev_derivatives(const Model& model, NodeBlocks& d_prev, NodeBlocks& d_prev2);

double gravity_energy(const Model& model, const Eigen::VectorXd& x, Eigen::VectorXd* grad);

// the terms of the step problem (energy_term.hpp); inertia only in dynamic steps
const EnergyTerm& inertia_term();
const EnergyTerm& gravity_term();

}  // namespace sinew
