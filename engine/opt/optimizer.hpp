#pragma once
// Gauss-Newton direct shooting (paper III): minimize over keyframes z
//   O(z) = w_com sum_k |COM_k(x_k(z)) - target_k|^2 / L^2
//        + w_slack sum_k sum_c Q(eps - Gamma_kc(x_k(z), u_k(z)))          (Eqs. 5, 13)
// (L the body length, so w_com is scale-free) with the Jacobians from forward
// sensitivities. Each iteration: sensitivities at the current rollout, a
// Levenberg-Marquardt-damped Gauss-Newton step on the free (not bound-active)
// parameters, and a projected line search that only accepts a decrease.
// Runs on any thread: progress through a callback, cancellation through a flag.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "control/parameterization.hpp"
#include "diff/sensitivity.hpp"
#include "model/model.hpp"
#include "opt/gait.hpp"
#include "opt/discovery.hpp"
#include "opt/objective.hpp"
#include "opt/report.hpp"
#include "sim/rollout.hpp"

namespace sinew {

struct OptimizationProblem {
  std::shared_ptr<const Model> model;  // the robot with this gait's incline
  GaitSettings gait;
  Eigen::VectorXd rest_state;          // settled initial state x_0 = x_{-1}
  std::vector<Eigen::Vector3d> targets;
  // the settled state's fastest node speed [m/s]; when it did not come to rest (a slope the
  // viscous friction law cannot hold), settle_note says so and how fast it still crept
  double settle_speed = 0;
  int settle_steps = 0;
  std::string settle_note;
};

// builds the problem: settles the robot and computes the targets
// (a kCancelled error if `cancel` becomes true while it settles)
Result<OptimizationProblem> make_problem(std::shared_ptr<const Model> model, const GaitSettings& gait,
                                         const std::atomic<bool>* cancel = nullptr);

enum class OptimizerMethod {
  kGaussNewton,  // forward sensitivities (the full Jacobian) and Gauss-Newton steps (the paper's method)
  kLbfgs,        // adjoint gradients and limited-memory BFGS steps
};

// discovery's candidate walking slower than this fraction of the target's speed: Gauss-Newton
// (and co-design, job/codesign_task.cpp) tracks the path's pace instead of the path
constexpr double kPacedBelow = 0.75;

struct OptimizerOptions {
  OptimizerMethod method = OptimizerMethod::kGaussNewton;
  int max_iterations = 10;
  int max_line_search = 8;   // rollouts per iteration at most
  double relative_tolerance = 1e-4;    // stop when an iteration improves O by less than this fraction
  // Gauss-Newton drops the residuals' second derivatives. An objective whose residuals stay
  // large at its minimum needs them (a turn, whose heading lags the path at every step), and
  // there Gauss-Newton crawls. After a Gauss-Newton iteration that lowers O by less than this
  // fraction, or finds no decrease, the remaining iterations use L-BFGS on adjoint gradients,
  // whose curvature pairs see those terms (0: never switch)
  double quasi_newton_below = 1e-3;
  // continuation towards a sharp turn: for a target path that turns by more than this
  // [deg], after the direct run (the gait's own targets from the start) the optimizer runs
  // again from the same start in stages, each turning at most this much more (the path with
  // its turns scaled down, opt/gait.hpp partly_turned_targets: gentler arcs), each from the
  // last stage's result and the last on the gait's own targets; the lower objective of the
  // two is kept, so the result is never worse than the direct run's. Why stages: from a
  // straight walk, the first direct steps trade the walk's stride for heading and the run
  // stops in a slow turn, while gentler arcs first keep the stride. Why both runs: the
  // continuation is not always the better one (BENCHMARKS.md). 0: the direct run only
  double turn_per_stage_deg = 30;
  int sensitivity_threads = 2;
  // gait discovery before the local method (opt/discovery.hpp): z0 is then only one of its
  // candidates; its cancel flag is `cancel`
  bool discover = false;
  DiscoveryOptions discovery;
  // after discovery: Gauss-Newton tracks the path's pace when discovery walked slower than the
  // target, and discovery's candidate is kept when it walks faster over cycles 3-4 than the
  // result (OptimizationResult::paced_by_discovery, kept_discovery); false: neither (for tests)
  bool keep_discovery_floor = true;
  std::function<void(const DiscoveryProgress&)> on_discovery;
  std::function<void(const IterationReport&, const Eigen::VectorXd& z, const Trajectory& best)> on_iteration;
  const std::atomic<bool>* cancel = nullptr;
};

// why an optimization stopped; the message for users comes from stop_message()
enum class OptimizerStop {
  kIterationLimit,       // ran its iterations
  kConverged,            // an iteration improved the objective by less than the relative tolerance
  kStationary,           // the projected gradient is zero
  kNoDecrease,           // no trial along the step direction decreased the objective (converged or stuck)
  kTrialsFailed,         // no decrease, and some trial rollouts did not simulate
  kDerivativesFailed,    // the sensitivities or the adjoint gradient could not be computed
  kCancelled,            // OptimizerOptions::cancel was set
};
const char* to_string(OptimizerStop reason);

struct OptimizationResult {
  Eigen::VectorXd z;                      // best parameters found
  Eigen::MatrixXd controls, controls_post;  // K by #motors: u(z) and zero-slack u_post
  Trajectory trajectory;                  // the rollout of the best z
  ObjectiveValue objective;
  std::vector<IterationReport> iterations;
  OptimizerStop stop = OptimizerStop::kIterationLimit;
  std::string stop_detail;                // what the reason alone does not say (which trial failed, ...)
  std::string stop_message() const;       // to_string(stop), with the detail
  std::optional<DiscoveryReport> discovery;  // when discovery ran
  // the continuation towards a sharp turn, when it ran (OptimizerOptions::turn_per_stage_deg);
  // `iterations` above are those of the run kept: the direct one, or the continuation's last stage
  std::optional<ContinuationReport> continuation;
  // the best controls with the cycle played four times (prep + 4 cycles): speeds of cycles
  // 1-2 and 3-4 [body lengths / min]; a gait that keeps walking has sustained >= 0.9 first
  double speed_cycles_12 = 0, speed_cycles_34 = 0;
  // never less than discovery found (issue 27): discovery's candidate walked slower than the
  // target, so Gauss-Newton tracked the path's pace (a free COM offset, as discovery ranks)
  // rather than standing near a path it cannot keep up with; and when Gauss-Newton's controls
  // still walked slower over cycles 3-4 than discovery's, discovery's were kept
  bool paced_by_discovery = false;
  bool kept_discovery = false;
  double discovery_speed_cycles_34 = 0;   // [body lengths / min] discovery's candidate over cycles 3-4 (when it ran)
  std::string sustained_failure;          // why the four-cycle rollout did not simulate, if it did not
  double total_seconds = 0;
  double mean_rollout_seconds = 0, mean_sensitivity_seconds = 0, mean_iteration_seconds = 0;
};

Result<OptimizationResult> optimize(const OptimizationProblem& problem, const ControlParameterization& param,
                                    const Eigen::VectorXd& z0, const OptimizerOptions& options = {});

// reporting
// COM speed over the two cyclic phases, in body lengths per minute: for a line target the
// progress along its heading (negative when the robot goes backwards or slides downhill),
// otherwise the straight-line distance covered in the ground plane
double speed_body_lengths_per_minute(const Model& model, const Trajectory& tr, const GaitTiming& timing,
                                     const TargetPath* target = nullptr);
double heading_change_deg(const Model& model, const Trajectory& tr, const GaitTiming& timing);
// the cycle's controls repeated: prep + `cycles` cycles (rows beyond the two-cycle horizon
// repeat the second cycle, which equals the first)
Eigen::MatrixXd repeat_cycles(const Eigen::MatrixXd& controls, const GaitTiming& timing, int cycles);
// COM speed over cycles [first, last] (1-based) of a trajectory of prep + n cycles, as
// speed_body_lengths_per_minute measures it [body lengths / min]
double speed_over_cycles(const Model& model, const Trajectory& tr, const GaitTiming& timing, int first, int last,
                         const TargetPath* target = nullptr);
// the heading change the target path asks for over the cycles [deg]: an arc's swept angle
// (negative to the right), a polyline's turn between its first and last segment, 0 for a line
double target_heading_change_deg(const TargetPath& target, const GaitTiming& timing, double time_step);
// yaw of a state relative to the rest shape (mass-weighted 2D rotation fit in the ground plane) [rad]
double yaw_angle(const Model& model, const Eigen::VectorXd& x);

// what a designer is told about a result, in words: whether it walks along its target, how
// fast against the target's speed, and whether a turn turned; when nothing moves the robot,
// what the search tried and where to look
struct GaitVerdictInputs {
  double target_speed = 0;        // [m/s]
  double speed = 0;               // achieved along the target over the cycles [m/s]
  double target_heading_change_deg = 0, heading_change_deg = 0;
  int discovery_evaluations = 0;  // 0 when discovery did not run
  std::string discovery_origin;
  double discovery_speed = 0;     // [m/s], the best candidate's
  bool optimized = true;          // false: the controls were evaluated as given (no iterations, no discovery)
  double max_tilt_deg = 0;        // the motion's largest tilt from upright (tilt_deg)
  double tilt_bound_deg = 180;    // the gait's max_tilt_deg: beyond it the motion is a fall
  double speed_cycles_12 = 0, speed_cycles_34 = 0;  // [body lengths / min] with the cycle played four times (0, 0: not run)
  bool paced_by_discovery = false;  // Gauss-Newton tracked the path's pace (OptimizationResult)
  bool kept_discovery = false;      // discovery's candidate was kept: Gauss-Newton's walked slower
  double foot_lift = -1;          // [m] the most any node that touched the ground at rest rose above it (< 0: not measured)
};
std::string gait_verdict(const GaitVerdictInputs& in);

}  // namespace sinew
