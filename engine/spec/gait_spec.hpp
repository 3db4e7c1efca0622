#pragma once
// GaitSpec: one gait of a robot (the robot file's "gaits" object, one entry per
// name): the phases of the motion, what the centre of mass should follow and the
// optimizer's weights (paper Eq. 5, 13; Fig. 3). Plain data, part of RobotSpec;
// the optimizer (opt/) reads it, the robot-file reader and writer
// (spec/robot_json.cpp) and validate_robot walk its fields with visit_gait_fields.
// All quantities are SI: metres, seconds, newtons.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace sinew {

// the phases of a gait's motion: a preparatory phase, then the same cycle twice
struct GaitTiming {
  int prep_steps = 24;
  int cycle_steps = 72;
  int keyframes = 4;  // per cycle
  int total_steps() const { return prep_steps + 2 * cycle_steps; }
  bool operator==(const GaitTiming&) const = default;
};

// what a motor control value means
enum class ControlMode {
  kContraction,  // controls are contracted lengths u per motor [m] (paper II-B)
  kTension,      // controls are cable tensions tau >= 0 per motor [N] (paper appendix A)
};

// the path the centre of mass should follow on the ground, from the rest COM
struct TargetPath {
  enum class Kind { kLine, kArc, kPolyline };
  Kind kind = Kind::kLine;
  double speed = 0.02;            // [m/s] along the path
  double heading_deg = 0;         // line: direction in the ground plane, 0 = +x, 90 = +z (left)
  double radius = 0.15;           // arc [m]
  bool turn_left = false;         // arc: turn towards +z (left) or -z (right), starting along +x
  std::vector<Eigen::Vector2d> polyline;  // (x, z) offsets from the rest COM [m], walked at `speed`
  bool operator==(const TargetPath&) const = default;
};

struct GaitSpec {
  std::string name = "walk";      // its key in the robot file's "gaits" (not stored inside the gait)
  std::string description;        // free text for people
  GaitTiming timing;
  bool symmetric = true;
  ControlMode mode = ControlMode::kContraction;
  TargetPath target;
  double incline_deg = 0;         // overrides the robot's ground incline for this gait
  double com_weight = 1.0;        // on the horizontal COM error sum_k |COM_k - target_k|^2 over (x, z) (scale-free: objective.hpp)
  double com_height_weight = 0;   // on the COM height error (y): free by default, as in the paper's top-down Fig. 3
  bool com_offset_free = false;   // "com_offset": "free" tracks the path's shape and speed up to a constant horizontal
                                  // offset (the mean COM error over the horizon), "fixed" (the paper's Eq. 5) from the rest COM
  double heading_weight = 1.0;    // on the heading error [rad^2]: the body facing along the target path's tangent;
                                  // scale-free like the COM term, 1 rad counting as one body length of COM error
                                  // (0: the paper's objective, COM only)
  double slack_weight = 1e-3;     // on the slack-eating regularizer Q(eps - Gamma) (Eq. 13): takes in slack, small
                                  // enough that tracking the path dominates (at 1e-2 it was half the objective)
  double slack_epsilon = 1e-3;    // eps [m]
  double initial_value = 0.002;   // initial keyframe value [m] (or [N] in tension mode)
  // optional initial guess per motor name: one value per keyframe (others start at initial_value)
  std::map<std::string, std::vector<double>> initial_keyframes;
  double max_tension = 2.0;       // [N] upper bound on tension controls
  int iterations = 10;            // Gauss-Newton iteration cap
  std::string warm_start;         // optional: name of another gait whose result starts this one
  // gait discovery (opt/discovery.hpp), run when there is neither a warm start nor initial_keyframes
  int search_seed = 1;            // the search's random seed
  int search_generations = 6;     // CMA-ES generations after the structured seeds (0: seeds only)
  bool operator==(const GaitSpec&) const = default;
};

// the optimizer's name for it
using GaitSettings = GaitSpec;

// Every stored field of a gait, listed once: its key in the file, the member and
// the range a number must lie in. The robot-file reader, its writer and
// validate_robot each walk this list (Drake's Serialize(Archive*)), so a new field
// is its declaration above and one line here. `Gait` is GaitSpec or const GaitSpec;
// the visitor is called as v(key, member) or v(key, member, lo, hi).
template <class Visitor, class Gait>
void visit_gait_fields(Visitor& v, Gait& g) {
  v("description", g.description);
  v("prep_steps", g.timing.prep_steps, 1, 10000);
  v("cycle_steps", g.timing.cycle_steps, 2, 10000);
  v("keyframes", g.timing.keyframes, 1, 64);
  v("symmetric", g.symmetric);
  v("control", g.mode);
  v("target", g.target);
  v("incline_deg", g.incline_deg, -60.0, 60.0);
  v("com_weight", g.com_weight, 0.0, 1e12);
  v("com_height_weight", g.com_height_weight, 0.0, 1e12);
  v("com_offset", g.com_offset_free, "free", "fixed");
  v("heading_weight", g.heading_weight, 0.0, 1e12);
  v("slack_weight", g.slack_weight, 0.0, 1e12);
  v("slack_epsilon", g.slack_epsilon, 0.0, 1.0);
  v("initial_value", g.initial_value, -1.0, 10.0);
  v("initial_keyframes", g.initial_keyframes);  // after keyframes: one value per keyframe
  v("max_tension", g.max_tension, 0.0, 1e4);
  v("iterations", g.iterations, 0, 10000);
  v("warm_start", g.warm_start);
  v("search_seed", g.search_seed, 0, 1000000000);
  v("search_generations", g.search_generations, 0, 1000);
}

// the fields of a target path of its kind (the kind itself is the file's "type"),
// walked the same way; v(key, flag, when_true, when_false) is a flag stored as one of two words
template <class Visitor, class Target>
void visit_target_fields(Visitor& v, Target& t) {
  v("speed", t.speed, 0.0, 10.0);
  switch (t.kind) {
    case TargetPath::Kind::kLine:
      v("heading_deg", t.heading_deg, -360.0, 360.0);
      break;
    case TargetPath::Kind::kArc:
      v("radius", t.radius, 1e-3, 1e3);
      v("turn", t.turn_left, "left", "right");
      break;
    case TargetPath::Kind::kPolyline:
      v("points", t.polyline);  // at least two
      break;
  }
}

}  // namespace sinew
