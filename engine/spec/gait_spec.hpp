#pragma once
// GaitSpec: one gait of a robot (the robot file's "gaits" object, one entry per
// name): the phases of the motion, what the centre of mass should follow and the
// optimizer's weights (paper Eq. 5, 13; Fig. 3). Plain data, part of RobotSpec;
// the optimizer (opt/) reads it; its fields are listed once, in visit_fields below.
// All quantities are SI: metres, seconds, newtons.
#include <map>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/field.hpp"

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
  double max_tilt_deg = 30;       // a gait leaning further than this from upright is penalized (the upright term):
                                  // a fall is not a gait
  double tilt_weight = 10;        // on the lean beyond the bound, (1 - cos tilt) - (1 - cos max_tilt), squared, per step
  double slack_weight = 1e-3;     // on the slack-eating regularizer Q(eps - Gamma) (Eq. 13): takes in slack, small
                                  // enough that tracking the path dominates the objective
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

// the words of the file
inline std::span<const EnumWord<ControlMode>> enum_words(ControlMode) {
  static constexpr EnumWord<ControlMode> w[] = {{ControlMode::kContraction, "contraction"}, {ControlMode::kTension, "tension"}};
  return w;
}
inline std::span<const EnumWord<TargetPath::Kind>> enum_words(TargetPath::Kind) {
  static constexpr EnumWord<TargetPath::Kind> w[] = {
      {TargetPath::Kind::kLine, "line"}, {TargetPath::Kind::kArc, "arc"}, {TargetPath::Kind::kPolyline, "polyline"}};
  return w;
}

// Every stored field of a gait, listed once (common/field.hpp): the robot-file reader,
// its writer, validate_robot, the editor and the reference walk this list.
template <class V, FieldsOf<GaitSpec> G>
void visit_fields(V& v, G& g) {
  v(Field("description").named("Description").omit_default(), g.description);
  v(Field("prep_steps").named("Preparatory steps").within(1, 10000).about("steps before the cycles start (the robot gets into its gait)"), g.timing.prep_steps);
  v(Field("cycle_steps").named("Cycle steps").within(2, 10000).about("steps in one cycle; the motion is the preparatory phase and two cycles"), g.timing.cycle_steps);
  v(Field("keyframes").named("Keyframes per cycle").within(1, 64).about("spline keyframes per motor and cycle: the optimizer's parameters"), g.timing.keyframes);
  v(Field("symmetric").named("Bilateral symmetry").about("mirror partners play the same signal half a period apart (fewer parameters, straighter gaits)"), g.symmetric);
  v(Field("control").named("Controls").about("what the optimizer controls: cable contraction u (the paper), or cable tension"), g.mode);
  v(Field("target").named("Target path"), g.target);
  v(Field("incline_deg").named("Incline").in("deg").within(-60.0, 60.0).about("ground slope rising along +x for this gait (gravity is rotated); overrides the robot's incline"), g.incline_deg);
  v(Field("com_weight").named("COM weight").within(0.0, 1e12).about("weight of tracking the target path (horizontal position)"), g.com_weight);
  v(Field("com_height_weight").named("COM height weight").within(0.0, 1e12).about("weight of the COM's height error (0: height is free, as in the paper)"), g.com_height_weight);
  v(Field("com_offset").named("COM offset").words("free", "fixed").about("free: track the path's shape and speed wherever along it the robot stands; fixed: from the rest position, as in the paper"), g.com_offset_free);
  v(Field("heading_weight").named("Heading weight").within(0.0, 1e12).about("weight of the body's heading error against the path's direction, per rad^2 (0: the paper's objective)"), g.heading_weight);
  v(Field("max_tilt_deg").named("Max tilt").in("deg").within(0.0, 180.0).about("how far the body may lean from upright before the objective counts against it (a fall is not a gait)"), g.max_tilt_deg);
  v(Field("tilt_weight").named("Tilt weight").within(0.0, 1e12).about("weight of leaning beyond the max tilt, on (1 - cos tilt) beyond (1 - cos max tilt), squared (0: leaning is free)"), g.tilt_weight);
  v(Field("slack_weight").named("Slack weight").within(0.0, 1e12).about("weight of the slack-eating regularizer (keeps cables taut)"), g.slack_weight);
  v(Field("slack_epsilon").named("Slack epsilon").in("m").within(0.0, 1.0).about("the regularizer pulls cables to at least this much stretch"), g.slack_epsilon);
  v(Field("initial_value").named("Initial keyframe value").in("m").within(-1.0, 10.0).about("starting keyframe value for motors without an initial guess ([N] in tension mode)"), g.initial_value);
  // after keyframes: one value per keyframe
  v(Field("initial_keyframes").named("Initial keyframes").omit_default(), g.initial_keyframes);
  v(Field("max_tension").named("Max tension").in("N").within(0.0, 1e4).about("upper bound on tension controls"), g.max_tension);
  v(Field("iterations").named("Gauss-Newton iterations").within(0, 10000).about("the iteration cap"), g.iterations);
  v(Field("warm_start").named("Warm start gait").omit_default(), g.warm_start);
  v(Field("search_seed").named("Search seed").within(0, 1000000000).about("gait discovery's random seed (runs when there is no warm start and no initial guess)"), g.search_seed);
  v(Field("search_generations").named("Search generations").within(0, 1000).about("CMA-ES generations of gait discovery at most (0: the structured seeds only)"), g.search_generations);
}

// a target path: its kind ("type") first, then the fields of that kind
template <class V, FieldsOf<TargetPath> T>
void visit_fields(V& v, T& t) {
  using K = TargetPath::Kind;
  v(Field("type").named("Path").required(), t.kind);
  v(Field("speed").named("Speed").in("m/s").within(0.0, 10.0).about("how fast the target moves along the path during the cycles"), t.speed);
  v(Field("heading_deg").named("Heading").in("deg").within(-360.0, 360.0).about("direction on the ground: 0 is +x (forward), 90 is +z (left)").only_if(t.kind == K::kLine, "only applies to a line target"), t.heading_deg);
  v(Field("radius").named("Radius").in("m").within(1e-3, 1e3).about("of the turn, starting along +x").only_if(t.kind == K::kArc, "only applies to an arc target"), t.radius);
  v(Field("turn").named("Turn").words("left", "right").about("towards the robot's left (+z) or right").only_if(t.kind == K::kArc, "only applies to an arc target"), t.turn_left);
  v(Field("points").named("Points").in("m").shaped("[x, z] (metres, from the rest COM)").only_if(t.kind == K::kPolyline, "only applies to a polyline target"), t.polyline);
}

}  // namespace sinew
