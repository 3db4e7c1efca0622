#pragma once
// The targets the optimizer tracks for a gait (GaitSettings, spec/gait_spec.hpp,
// stored with the robot under "gaits" in its file): the centre of mass follows a
// path on the ground (paper Eq. 5, Fig. 3), starting at the robot's rest COM.
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "control/parameterization.hpp"
#include "model/model.hpp"
#include "sim/step_problem.hpp"
#include "spec/gait_spec.hpp"

namespace sinew {

// the starting parameters of a gait: initial_keyframes by motor name (initial_value for
// motors not named), clamped to the parameterization's bounds; a mirrored motor in a
// symmetric gait follows its partner, so its own entry is not used
Result<Eigen::VectorXd> initial_parameters(const Model& model, const ControlParameterization& param,
                                           const GaitSettings& gait);

// per-step COM targets for steps 1..K (index k-1), from the rest COM; the target stays
// at rest during the preparatory phase and moves along the path during the cycles
std::vector<Eigen::Vector3d> target_com(const TargetPath& path, const Eigen::Vector3d& rest_com, const GaitTiming& timing,
                                        double time_step);

// how far the targets turn [deg]: the sum of the (wrapped) angles between successive moves
// in the ground plane, positive to the left (+z); 0 for a line or a target that never moves
double target_turn_deg(const std::vector<Eigen::Vector3d>& targets);

// the targets turned only `fraction` (0..1) of the way: each move keeps its length and its
// step, but its direction has turned `fraction` times as far from the first move's as the
// path's has (an arc becomes the arc of radius r / fraction, a polyline's corners turn
// `fraction` as much; 0 is the straight line along the first move, covering the same
// distance by each step); the COM height is the path's. A continuation stage towards a
// sharp turn (OptimizerOptions::turn_per_stage_deg)
std::vector<Eigen::Vector3d> partly_turned_targets(const std::vector<Eigen::Vector3d>& targets, double fraction);

}  // namespace sinew
