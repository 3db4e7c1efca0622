#pragma once
// Rollouts: a sequence of implicit Euler steps under a control trajectory.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/simulator.hpp"

namespace sinew {

struct Trajectory {
  // states[0] is the initial state x_0 (with x_{-1} = initial_prev); states[k] follows step k
  std::vector<Eigen::VectorXd> states;
  Eigen::VectorXd initial_prev;      // x_{-1}
  Eigen::MatrixXd controls;          // K by #motors: row k-1 drives step k
  ControlMode mode = ControlMode::kContraction;
  std::vector<StepReport> reports;   // one per step taken
  int failed_step = -1;              // first step that did not converge, -1 if all did
  bool cancelled = false;
  bool ok() const { return failed_step < 0 && !cancelled && reports.size() + 1 == states.size() &&
                           static_cast<Eigen::Index>(reports.size()) == controls.rows(); }
  int steps() const { return static_cast<int>(reports.size()); }
  const Eigen::VectorXd& prev_of(int k) const { return k == 0 ? initial_prev : states[k - 1]; }
};

// the problem step k (1-based) of a trajectory solved: its previous states and controls
StepProblem step_problem(const Model& model, const Trajectory& trajectory, int step);

struct RolloutOptions {
  // called after every step; return false to cancel
  std::function<bool(int step, const StepReport& report)> on_step;
  bool stop_on_failure = true;  // a non-converged step ends the rollout (its state is kept)
};

Trajectory rollout(Simulator& sim, const Eigen::VectorXd& x0, const Eigen::VectorXd& x_prev,
                   const Eigen::MatrixXd& controls, const RolloutOptions& options = {},
                   ControlMode mode = ControlMode::kContraction);

// lets the robot come to rest under gravity with zero controls, starting from x
// at rest (dynamic steps until the fastest node moves slower than
// velocity_tolerance). Returns the report of the last step; x is the settled state.
struct SettleResult {
  Eigen::VectorXd x;
  int steps = 0;
  double max_speed = 0;  // [m/s] at the end
  StepStatus status = StepStatus::kConverged;
  bool cancelled = false;
};
// `cancel`, if given, is checked before every step; `record`, if given, gets every converged
// step's report and state appended (calibration differentiates the settling)
SettleResult settle(Simulator& sim, const Eigen::VectorXd& x, int max_steps = 400, double velocity_tolerance = 1e-4,
                    const std::atomic<bool>* cancel = nullptr, Trajectory* record = nullptr);

// what the body carries, on what, against its stiffness: a soft or small body, or a heavy
// motor assembly, explained to a designer
struct LoadReport {
  double body_mass = 0, motor_mass = 0;  // [kg]
  double support_area = 0;               // [m^2] the lowest faces (within 1 mm, or 2% of its height, of the ground)
  double pressure = 0;                   // [Pa] its weight over that area
  double youngs_modulus = 0;             // [Pa]
  double squash = 0;                     // pressure / modulus: the strain its feet would take
  double height = 0;                     // [m] of its centre of mass above its lowest point, at rest
  double sag = 0;                        // [m] how far its centre of mass came down (at `x`)
  bool too_soft() const { return squash > 0.25 || sag > 0.3 * height; }
};
// x: the state to measure the sag at (the last state settle reached)
LoadReport load_report(const Model& model, const Eigen::VectorXd& x);


}  // namespace sinew
