#pragma once
// The design derivatives (diff/design_sensitivity.hpp) against finite differences: the mixed
// derivative d(grad E_cables)/dd and dGamma/dd against central differences of the energy's
// gradient, and whole-trajectory dx_k/dd (through the settling) against central differences of
// whole rollouts, each settled for the same number of steps. Used by the tests and by
// `check-derivatives --design`.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "model/cable_design.hpp"
#include "model/model.hpp"
#include "spec/gait_spec.hpp"

namespace sinew {

struct DesignEnergyCheck {
  double gradient_error = 0;  // |D - FD| / |FD| over the sampled columns of d(grad E)/dd
  double gamma_error = 0;     // the same for dGamma/dd
  int columns = 0;
};
struct DesignEnergyCheckOptions {
  unsigned seed = 1;
  double eps = 1e-7;          // [m]
  double offset = 1e-3;       // the design is checked at random offsets of up to this [m]
  double stretch = 0.004;     // contractions u [m] that stretch the cables (Gamma > 0) at the test state
  ControlMode mode = ControlMode::kContraction;
  int max_columns = 1000;
};
// at a random state near rest (a small random deformation) and a random design offset
DesignEnergyCheck check_design_energy_derivatives(const Model& model, const DesignEnergyCheckOptions& options = {});

struct DesignTrajectoryCheck {
  int column = -1;            // design parameter, or -1 for the random direction
  double state_error = 0;     // |X d - FD| / |FD| over the settled state and every gait step, stacked
  double com_error = 0;       // the same for the COM
  double gamma_error = 0;     // the same for the cable deformations Gamma_k
};
struct DesignTrajectoryCheckOptions {
  GaitTiming timing{4, 12, 4};
  unsigned seed = 1;
  double eps = 1e-6;          // [m]
  double newton_tolerance = 1e-11;
  int max_columns = 4;        // design columns checked (spread over the parameters), plus one random direction
  int threads = 2;
};
// random controls (contractions of 2-8 mm), the model's cable points at their bindings
Result<std::vector<DesignTrajectoryCheck>> check_design_trajectory_sensitivities(
    const std::shared_ptr<const Model>& model, const DesignTrajectoryCheckOptions& options = {});

}  // namespace sinew
