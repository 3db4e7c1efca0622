#pragma once
// Co-design of cable attachment points with the controls (issue 27, item 3; docs/design.md
// "Co-design"): Gauss-Newton over [keyframes z; cable point offsets d] with exact Jacobians from
// the design sensitivity recurrence (diff/design_sensitivity.hpp), through the settled rest
// state. Minimizes
//   F(z, d) = O_gait(z, d) + w_turn sum_c T_c(d)^2 + w_gap sum_segments ((s_min - |seg|)_+ / s_min)^2
// with T_c the total turning of cable c (model/cable_design.hpp cable_turning) and the gait's
// COM targets following the settled state's COM (they start where the robot stands). Per
// iteration each point moves at most `trust_radius` along each tangent axis; after an accepted
// step a point that left its triangle is bound afresh to the closest surface point (and the
// result simulated again: the step is kept only if F still decreased), every offset restarts
// from zero. Points closer than min_spacing are penalized, and a step that would bring a cable's
// points closer than it (where they were not already) is refused. Gauss-Newton only (no L-BFGS
// hand-over, no turn continuation).
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "control/parameterization.hpp"
#include "mesh/mesh.hpp"
#include "model/cable_design.hpp"
#include "model/model.hpp"
#include "opt/gait.hpp"
#include "opt/objective.hpp"
#include "opt/report.hpp"
#include "sim/rollout.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

struct CodesignOptions {
  int max_iterations = 10;
  int max_trials = 8;              // rollouts per iteration at most
  double trust_radius = 3e-3;      // [m] per point and tangent axis per iteration
  double min_spacing = 5e-3;       // [m] between consecutive points of a cable
  double spacing_weight = 1.0;
  double turning_weight = 1e-4;    // [1/rad^2]
  double relative_tolerance = 1e-4;
  int threads = 2;
  std::function<void(const struct CodesignIteration&)> on_iteration;
  const std::atomic<bool>* cancel = nullptr;
};

struct CodesignIteration {
  int iteration = 0;
  double objective = 0;        // F
  double gait_objective = 0;   // O_gait
  double regularizer = 0;      // the turning and spacing terms
  std::vector<ObjectiveTermValue> terms;  // O_gait per term
  double com = 0, slack = 0;   // its "com" and "slack" terms
  double max_point_move = 0;   // [m] the largest point displacement of the accepted step
  int rebound = 0;             // points bound to another triangle after it
  bool accepted = false;
  int trials = 0;
  double seconds = 0, sensitivity_seconds = 0, rollout_seconds = 0;
  // the design and controls after this iteration (the start's for iteration 0), for a caller
  // that shows them: the bound design's model (compiled with the gait's incline), the keyframe
  // parameters, and the motion from its settled state (valid during the callback only)
  std::shared_ptr<const Model> model;
  Eigen::VectorXd z;
  const Trajectory* trajectory = nullptr;
};

// what a maker needs to know about one cable of a design
struct CableDesignReport {
  std::string name;
  std::vector<Eigen::Vector3d> points;  // rest positions [m]
  double length = 0;                    // rest length [m]
  double turning_deg = 0;               // total turning
  double min_spacing = 0;               // [m]
  SurfaceDeparture departure;           // where it leaves the surface between points
};
std::vector<CableDesignReport> cable_design_report(const Model& model);

struct CodesignResult {
  RobotSpec start_spec, found_spec;     // cable points by position (found_spec: motor ranges refitted)
  std::shared_ptr<const Model> model;   // the found design (compiled with the gait's incline)
  std::vector<CableDesignReport> start_design, found_design;
  Eigen::VectorXd z;                    // keyframe parameters found
  Eigen::MatrixXd controls;
  Trajectory trajectory;                // of the found design and controls, from its settled state
  Eigen::VectorXd rest_state;
  std::vector<Eigen::Vector3d> targets;
  ObjectiveValue objective;             // the gait objective at the end
  double regularizer = 0;
  std::vector<CodesignIteration> iterations;  // 0: the start
  std::string stop;
  std::vector<std::string> notes;       // motor ranges refitted, controls clamped to them, ...
  double total_seconds = 0, mean_iteration_seconds = 0, mean_sensitivity_seconds = 0;
};

// spec: the robot (its incline is the gait's); z0 within the parameterization's bounds
Result<CodesignResult> codesign(const RobotSpec& spec, const TetMesh& mesh, const GaitSettings& gait,
                                const Eigen::VectorXd& z0, const CodesignOptions& options = {});

// the optimizer's iteration record of a co-design iteration (what the result file and the editor show)
IterationReport iteration_report(const CodesignIteration& iteration);

// the regularizer of a design and, if asked, its gradient and Gauss-Newton Hessian in d
double design_regularizer(const CableDesign& design, const Eigen::VectorXd& d, const CodesignOptions& options,
                          Eigen::VectorXd* gradient = nullptr, Eigen::MatrixXd* hessian = nullptr);

}  // namespace sinew
