#pragma once
// Gait settings (stored with the robot, under "gaits" in its file) and the
// targets the optimizer tracks: the centre of mass follows a path on the
// ground (paper Eq. 5, Fig. 3), starting at the robot's rest COM.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "control/parameterization.hpp"
#include "model/model.hpp"
#include "sim/step_problem.hpp"

namespace sinew {

struct TargetPath {
  enum class Kind { kLine, kArc, kPolyline };
  Kind kind = Kind::kLine;
  double speed = 0.02;            // [m/s] along the path
  double heading_deg = 0;         // line: direction in the ground plane, 0 = +x, 90 = +z (left)
  double radius = 0.15;           // arc [m]
  bool turn_left = false;         // arc: turn towards +z (left) or -z (right), starting along +x
  std::vector<Eigen::Vector2d> polyline;  // (x, z) offsets from the rest COM [m], walked at `speed`
};

struct GaitSettings {
  std::string name = "walk";
  GaitTiming timing;
  bool symmetric = true;
  ControlMode mode = ControlMode::kContraction;
  TargetPath target;
  double incline_deg = 0;         // overrides the robot's ground incline for this gait
  double com_weight = 1.0;        // on sum_k |COM_k - target_k|^2 [1/m^2 scale-free: see objective.hpp]
  double slack_weight = 1e-2;     // on the slack-eating regularizer Q(eps - Gamma) (Eq. 13)
  double slack_epsilon = 1e-3;    // eps [m]
  double initial_value = 0.002;   // initial keyframe value [m] (or [N] in tension mode)
  // optional initial guess per motor name: one value per keyframe (others start at initial_value)
  std::map<std::string, std::vector<double>> initial_keyframes;
  double max_tension = 2.0;       // [N] upper bound on tension controls
  int iterations = 10;            // Gauss-Newton iteration cap
  std::string warm_start;         // optional: name of another gait whose result starts this one
};

// all gaits of a robot from its gaits JSON (the robot file's "gaits" object)
Result<std::map<std::string, GaitSettings>> parse_gaits(const std::string& gaits_json);
std::string gait_to_json(const GaitSettings& gait);  // one gait as a JSON object

// the starting parameters of a gait: initial_keyframes by motor name (initial_value for
// motors not named), clamped to the parameterization's bounds; a mirrored motor in a
// symmetric gait follows its partner, so its own entry is not used
Result<Eigen::VectorXd> initial_parameters(const Model& model, const ControlParameterization& param,
                                           const GaitSettings& gait);

// per-step COM targets for steps 1..K (index k-1), from the rest COM; the target stays
// at rest during the preparatory phase and moves along the path during the cycles
std::vector<Eigen::Vector3d> target_com(const TargetPath& path, const Eigen::Vector3d& rest_com, const GaitTiming& timing,
                                        double time_step);

}  // namespace sinew
