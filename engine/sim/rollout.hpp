#pragma once
// Rollouts: a sequence of implicit Euler steps under a control trajectory.
#include <atomic>
#include <functional>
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
// `cancel`, if given, is checked before every step
SettleResult settle(Simulator& sim, const Eigen::VectorXd& x, int max_steps = 400, double velocity_tolerance = 1e-4,
                    const std::atomic<bool>* cancel = nullptr);

}  // namespace sinew
