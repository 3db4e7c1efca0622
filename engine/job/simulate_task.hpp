#pragma once
// Simulating a robot, the one way the command line (app/cmd_simulate.cpp) and a sweep's
// worker (sweep/task_runner.cpp) run it: compile, the controls from a file (or zero),
// settle under gravity (a body that collapses is refused), roll out, and the trajectory
// record. A step that does not converge ends the rollout but is not an error here: what was
// simulated is kept for the caller to save, and failed_step_message() says what to try.
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "common/result.hpp"
#include "io/trajectory_io.hpp"
#include "model/model.hpp"
#include "sim/rollout.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

struct SimulateTaskRequest {
  RobotSpec spec;
  std::string robot_path;     // for the trajectory record and messages
  std::string controls_path;  // a controls or result file; empty: every motor at zero
  int steps = 0;              // 0: the controls' length, else the robot's simulation.steps
  bool settle = true;         // first let the robot come to rest under gravity
};

struct SimulateTaskSink {
  // compiled and the controls read: the model, the steps to run and the controls file's own length
  std::function<void(const Model&, int steps, int controls_length)> loaded;
  std::function<void(const SettleResult&, double seconds)> settled;
  std::function<void(int steps)> rolling_out;  // just before the rollout
  std::function<void(int step, const StepReport&)> step;
};

struct SimulateTaskOutcome {
  std::shared_ptr<const Model> model;
  int steps = 0;               // asked for
  Trajectory trajectory;       // ends early at a step that did not converge (or when cancelled)
  TrajectoryRecord record;
  double rollout_seconds = 0;  // wall time of the rollout
};

Result<SimulateTaskOutcome> run_simulate_task(const SimulateTaskRequest& request, const SimulateTaskSink& sink = {},
                                              const std::atomic<bool>* cancel = nullptr);

// why the rollout stopped early and what to try; "" when it ran every step
std::string failed_step_message(const SimulateTaskOutcome& outcome);

}  // namespace sinew
