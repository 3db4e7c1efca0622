#pragma once
// Suggested cables (`sinew --headless rig`, the editor's "Suggest cables"): the feet of a
// body at rest, the legs above them, and a pair of cables per leg, one on its front face
// (+x, the walking direction) and one on its back face (-x), each from the hip to just
// above the foot, with a motor each whose range fits its cable, and mirror partners
// between legs that mirror each other across the body's left-right plane (z).
//
// How legs are told apart. The body is swept upwards in horizontal slices (the tets cut
// by the plane y = h). Each foot starts a part of the body below h (the nodes below h,
// joined by tet edges); a leg is that part while it stays one leg: it ends (the hip) at
// the first height where it joins another foot's part, or where its slice widens
// abruptly (to more than 1.8 times its width a little lower: the torso above a single
// leg). A foot whose part reaches the top of the body without ending, or ends within a
// few millimetres of the ground, has no leg.
//
// A body without legs (one large contact patch: a box, an inchworm) gets cables along
// its length instead: on its left (+z) and right (-z) sides, low (a third of its height:
// contracting one bends the body into an arch), as two halves a side (front and back)
// or, with one cable a leg, one cable a side; left and right mirror each other.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "mesh/mesh.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

struct RigOptions {
  // 2: a front (+x) and a back (-x) cable a leg; 1: one cable a leg, on its back face
  // (contracting it swings the foot backwards under the body: the stance stroke)
  int cables_per_leg = 2;
  // keep the spec's cables and motors and add the new ones after them (names made
  // unique); false: replace them (the default)
  bool keep_existing = false;
  // a body without legs gets cables along its length (see above); false: an error instead
  bool along_length_without_legs = true;
  int points_per_cable = 5;  // polyline points from the hip down (at least 2)
};

struct RigLeg {
  std::string name;                                 // its place: "front_left", "hind_right", "middle_left_2"
  int foot = -1;                                    // index into RigResult::feet
  Eigen::Vector3d foot_centroid = Eigen::Vector3d::Zero();  // [m]
  double hip_height = 0;                            // [m] where it joins the body
  double width_x = 0, width_z = 0;                  // [m] its slice's extent half way up
  int mirror_leg = -1;                              // the leg it mirrors across the body's left-right plane, -1: none
  std::vector<int> cables, motors;                  // indices into the rigged spec
};

struct RigFoot {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // [m]
  double area = 0;                                   // [m^2] projected on the ground
  int nodes = 0;
  double lifted = 0;                                 // [m] how far its lowest node is above the body's lowest (0: on it)
  int leg = -1;                                      // index into RigResult::legs, -1: no leg above it
  double leg_top = 0;                                // [m] where its part of the body stopped being a leg
  std::string why_no_leg;                            // when leg < 0
};

struct RigResult {
  RobotSpec spec;                 // the rigged robot
  std::vector<RigFoot> feet;      // largest contact area first
  std::vector<RigLeg> legs;
  bool along_length = false;      // no legs: cables along the body's sides
  bool symmetric = false;         // the body is left-right symmetric (mirror partners were sought)
  double foot_tolerance = 0;      // [m] a node this close to the ground is on it
  double lifted_tolerance = 0;    // [m] a patch this close is a foot that meshing lifted (it lands when it settles)
  double lowest = 0;              // [m] the body's lowest point (heights are measured from it)
  int first_new_cable = 0, first_new_motor = 0;  // the added ones start here (0 unless keep_existing)
  std::string summary() const;    // what was found and made, a line each
};

// the spec with suggested cables and motors for the given rest mesh (the spec's body).
// The result is checked to compile. Fails (kInvalidInput) when nothing touches the ground,
// or when no legs can be told apart and along_length_without_legs is off or the body is
// too flat for cables along its sides; the message says what was found and what to do.
Result<RigResult> suggest_cables(const RobotSpec& spec, const TetMesh& mesh, const RigOptions& options = {});

}  // namespace sinew
