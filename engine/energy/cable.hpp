#pragma once
// Cables (paper Eqs. 2-3): a polyline of surface-bound points with length L(x),
// deformation Gamma = L(x) - alpha and rest length alpha = alpha0 - u, where u is
// the contracted length its motor pulls in. Energy Q(Gamma): a stiff one-sided
// spring, so a slack cable (Gamma <= 0) holds no energy.
//
// Tension control (paper appendix A) replaces Q(Gamma) by tau * L(x).
#include <Eigen/Core>

#include "energy/energy_term.hpp"
#include "model/block_pattern.hpp"
#include "model/model.hpp"

namespace sinew {

// cable deformation Gamma = L(x) - (alpha0 - u) [m]
double cable_deformation(const Model& model, int cable, const Eigen::VectorXd& x, double contraction);

// sum over cables of Q(Gamma_c); contraction holds u per cable [m]
double cable_energy(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& contraction,
                    Eigen::VectorXd* grad, BlockMatrix* hess);

// d(grad E_cable)/d u: column c = Q''(Gamma_c) dL_c/dx  (3N by #cables)
void cable_gradient_contraction_derivative(const Model& model, const Eigen::VectorXd& x,
                                           const Eigen::VectorXd& contraction, Eigen::MatrixXd& out);

// tension control: sum over cables of tau_c L_c(x); tension in [N]
double cable_tension_energy(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& tension,
                            Eigen::VectorXd* grad, BlockMatrix* hess);
// d(grad E_tension)/d tau: column c = dL_c/dx
void cable_gradient_tension_derivative(const Model& model, const Eigen::VectorXd& x, Eigen::MatrixXd& out);

// the terms of the step problem (energy_term.hpp): one-sided springs in contraction
// mode, tau * L in tension mode
const EnergyTerm& cable_term();
const EnergyTerm& cable_tension_term();

}  // namespace sinew
