#pragma once
// Central finite differences, and the derivative checks used by the tests and
// by `sinew --headless check-derivatives`.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "energy/energy_term.hpp"
#include "model/model.hpp"

namespace sinew {

// relative error ||a - b|| / max(||b||, floor)
double relative_error(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& reference, double floor = 1e-12);

// d f / d x by central differences, for the listed coordinates (all if empty): #out by #coords
Eigen::MatrixXd fd_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
                            double eps, const std::vector<int>& coords = {});

struct DerivativeCheck {
  std::string term;       // e.g. "elastic: hessian"
  double error = 0;       // relative error against central differences
  double tolerance = 0;
  bool passed() const { return error <= tolerance; }
};

struct DerivativeCheckOptions {
  unsigned seed = 1;
  int max_columns = 48;       // Hessian/Jacobian columns sampled (all if the problem is smaller)
  double gradient_tolerance = 1e-6;
  double hessian_tolerance = 1e-5;
};

// every energy term's gradient, Hessian and mixed derivatives (controls,
// previous states) on `model` in a deformed, in-contact state with cables under
// tension; also the assembled step problem in both control modes
std::vector<DerivativeCheck> check_all_derivatives(const Model& model, const DerivativeCheckOptions& options = {});

// a deformed, in-contact test state: rest shape perturbed, squashed into the ground
Eigen::VectorXd deformed_test_state(const Model& model, unsigned seed, double sink = 1.0e-3);

}  // namespace sinew
