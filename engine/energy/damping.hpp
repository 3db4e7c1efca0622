#pragma once
// Material damping: a Kelvin-Voigt solid, a viscous stress on the rate of deformation in
// parallel with the elastic one (foams are viscoelastic; the paper has no damping, so it is
// off by default). With the linearized strain rate eps' = sym(dF/dt) and a Newtonian
// viscosity eta, the dissipation potential per unit rest volume is eta |eps'|^2, and its
// implicit-Euler incremental potential (Kane, Marsden, Ortiz, West 2000) over a step of h,
// with dF/dt ~ (F(x) - F(x^{k-1})) / h (F is linear in x on a linear tet):
//   E_damp(x; x^{k-1}) = (eta / h) sum_t V_t |sym(F_t(x) - F_t(x^{k-1}))|^2
// It is quadratic in x - x^{k-1}: its Hessian H_d is constant and d(grad)/d x^{k-1} = -H_d.
// Caveat of the linearized rate: a rigid rotation away from the rest orientation is damped
// a little (sym(W R) != 0 for a rotated body), negligible for eta well below E * h.
#include "energy/energy_term.hpp"

namespace sinew {

double damping_energy(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                      Eigen::VectorXd* grad, BlockMatrix* hess);

const EnergyTerm& damping_term();

}  // namespace sinew
