#pragma once
// Optimizing a gait, the one way the command line (app/cmd_optimize.cpp), a sweep's worker
// (sweep/task_runner.cpp) and the editor's background job (job/optimization_job.hpp) run
// it: prepare (compile with the gait's incline, parameterize, the start, settle), optimize
// (gait discovery first when the start is the default one), and the self-describing result
// record. The callers differ only in where the progress goes, and all of them say it in the
// words of the *_text functions below.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "io/result_io.hpp"
#include "job/result_record.hpp"
#include "mesh/mesh.hpp"
#include "opt/optimizer.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

// the steps before optimizing: compile with the gait's incline, parameterize, initial (or
// warm-start) parameters, settle
struct PreparedOptimization {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const ControlParameterization> param;
  Eigen::VectorXd z0;
  OptimizationProblem problem;
};
// warm_motor_names, if not empty, names the warm start's motors: they must be this robot's, in order
Result<PreparedOptimization> prepare_optimization(const RobotSpec& spec, const TetMesh* mesh, const GaitSettings& gait,
                                                  const std::optional<Eigen::MatrixXd>& warm_keyframes,
                                                  const std::atomic<bool>* cancel = nullptr,
                                                  const std::vector<std::string>& warm_motor_names = {});

// the optimizer's options for a gait: its iteration cap, and gait discovery when the start is
// neither a warm start nor the gait's own initial_keyframes
OptimizerOptions optimizer_options_for(const GaitSettings& gait, bool warm_start, int threads);

struct OptimizeTaskRequest {
  RobotSpec spec;
  std::shared_ptr<const TetMesh> mesh;   // the body mesh (null: loaded from spec.body)
  GaitSettings gait;                     // with any iteration cap already applied
  OptimizerMethod method = OptimizerMethod::kGaussNewton;
  bool quasi_newton_handover = true;     // false: Gauss-Newton never hands over to L-BFGS
  std::optional<double> turn_per_stage_deg;  // the optimizer's default when absent
  int threads = 2;                       // sensitivity and discovery workers
  std::optional<Eigen::MatrixXd> warm_keyframes;  // #motors by keyframes: start from an earlier result
  std::vector<std::string> warm_motor_names;      // the warm start's motors, checked against the robot's
  ResultSource source;                   // robot path and bytes for the result's hash
};

// what a caller hears while it runs (any may be empty)
struct OptimizeTaskSink {
  std::function<void(const PreparedOptimization&)> prepared;  // compiled and settled, before the first rollout
  std::function<void(const DiscoveryProgress&)> discovery;
  std::function<void(const IterationReport&, const Eigen::VectorXd& z, const Trajectory& best)> iteration;
};

struct OptimizeTaskOutcome {
  PreparedOptimization prepared;
  OptimizationResult result;
  ResultRecord record;
};

// a kCancelled error when cancelled while preparing; cancelled later, the best result so far
Result<OptimizeTaskOutcome> run_optimize_task(const OptimizeTaskRequest& request, const OptimizeTaskSink& sink,
                                              const std::atomic<bool>* cancel = nullptr);

// the keyframes and motor names of an earlier result file, into `request`
Status load_warm_start(const std::string& result_path, OptimizeTaskRequest& request);

// the result file and, beside it with .csv, the motor trajectories; `csv_path` gets that path
Status save_optimization_result(const std::string& path, const ResultRecord& record, std::string* csv_path = nullptr);

// progress, in the same words everywhere
std::string discovery_progress_text(const DiscoveryProgress& p);
// "direct run (then 2 continuation stages towards the 90 degree turn)" or "continuation stage 1
// of 2 (target turning 45 degrees)"; "" without a continuation
std::string stage_text(const IterationReport& r);
// "iteration 3 of at most 10: objective 1.23e-01 (com 1.1e-01, slack 1.3e-02), 2.15 BL/min, step
// 1.2e-03, 2 trials, 1.52 s", prefixed by the stage when a continuation runs
std::string iteration_progress_text(const IterationReport& r, double speed_body_lengths_per_min, int max_iterations);
// "com 1.2345e-01, slack 6.7e-02": the objective per term
std::string objective_terms_text(const std::vector<ObjectiveTermValue>& terms);

}  // namespace sinew
