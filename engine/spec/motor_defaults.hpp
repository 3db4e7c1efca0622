#pragma once
// Defaults of a new design. A new motor's contraction bounds from the cable it pulls. A fixed default (-10..30 mm)
// suits the paper's 13 cm robots, whose cables are 52-60 mm long: the Tripod and the Puppy
// contract them by at most 30 mm (about half their length) and let out 5 mm (about a
// tenth). On a small design the same millimetres ask a 13 mm cable to shorten by 230%
// (alpha = alpha0 - u turns negative: no real cable does that, and the simulated leg is
// crushed flat), on a large one they barely move it. So a new motor gets the paper's
// ratios of its cable's rest length instead.
#include <string>

namespace sinew {

struct RobotSpec;

struct ContractionBounds {
  double min = 0, max = 0;  // [m], bounds on u
};

// -10% .. +50% of the cable's rest length [m], rounded to 0.1 mm (max at least 0.1 mm)
ContractionBounds contraction_bounds_for_cable(double cable_length);

// The paper's motor assemblies: the Tripod's 2 motors weigh 44 g, the Puppy's 8 weigh 140 g,
// which is a 12 g platform and 16 g a motor (gearmotor, spool, clip). No motors: no assembly.
double paper_assembly_mass(int motors);  // [kg]
// after motors were added to or removed from a new design (the spec had `old_motors`): an
// assembly mass that was the paper's for the old count follows the new count; one the designer
// set stays. (Not for an opened robot: the Tripod's weighed 44 g is the paper's for 2 motors.)
void follow_motor_count(RobotSpec& spec, int old_motors);

// the paper's cast foam (FlexFoam-iT! III as cast): the Puppy's 90 g body over its 596 cm^3
inline constexpr double kPaperFoamDensity = 151.0;  // [kg/m^3]
inline constexpr double kPaperFoamModulus = 3.0e4;  // [Pa], the robots' Young's modulus
inline constexpr double kPaperGroundFriction = 2000.0;  // [1/m], both robots' ground
inline constexpr double kPaperGroundStiffness = 2000.0;  // [N/m]

// a new design as the editor's New and 'mesh --out X.json' make it: the paper's foam,
// ground and motor assembly rule (on the top nodes), a "walk" gait with bilateral symmetry
// only once mirror partners exist
RobotSpec new_design_spec(const std::string& name);
// a gait's symmetry asks for mirror partners: off where the design has none
void symmetry_where_mirrors(RobotSpec& spec);

}  // namespace sinew
