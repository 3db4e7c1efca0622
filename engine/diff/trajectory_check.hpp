#pragma once
// Whole-trajectory check of the sensitivities dx/dz against fourth-order
// central finite differences of rollouts (each parameter perturbed by
// +-eps, +-2 eps), used by the tests and by `check-derivatives --trajectory`.
#include <memory>
#include <vector>

#include "common/result.hpp"
#include "control/parameterization.hpp"
#include "model/model.hpp"
#include "sim/step_problem.hpp"

namespace sinew {

struct TrajectoryCheckOptions {
  GaitTiming timing{4, 12, 4};
  bool symmetric = false;
  unsigned seed = 1;
  double eps = 1e-6;             // parameter perturbation [m]
  int max_parameters = 1000;     // check every (P / max_parameters)-th parameter
  int threads = 2;
  double newton_tolerance = 1e-11;
  ControlMode mode = ControlMode::kContraction;  // kTension: z are cable tensions [N], eps in N
};

struct ParameterCheck {
  int parameter = 0;
  double state_error = 0;  // |dx/dz_p - FD| / |FD| over all steps stacked
  double com_error = 0;    // the same for the COM Jacobian column
};

Result<std::vector<ParameterCheck>> check_trajectory_sensitivities(const std::shared_ptr<const Model>& model,
                                                                   const TrajectoryCheckOptions& options = {});

}  // namespace sinew
