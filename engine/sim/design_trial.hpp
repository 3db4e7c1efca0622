#pragma once
// A new design from a surface, the way a designer makes one: placed (fitted to a length,
// on the ground), repaired where it needs it (the safe repairs, then CGAL's alpha wrap for
// what they cannot fix, as `sinew --headless mesh --repair` does), meshed within a node
// budget with its placement kept, given the paper's defaults (new_design_spec), rigged
// (suggest_cables) and checked (check_stand, with advice); the advice is then applied
// once and the robot checked again without advice. `sinew_bench --only zoo` runs it on
// the zoo (mesh/zoo.hpp) and public meshes; its tests assert the stand check's goal on it.
#include <string>

#include "mesh/mesh_io.hpp"
#include "model/rig.hpp"
#include "sim/stand_check.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

struct DesignTrialOptions {
  double fit_length = 0.13;   // [m] its longest horizontal extent (the paper's robots)
  int max_nodes = 700;        // the editor's default node budget
  bool repair = true;         // the safe repairs, then the wrap if it still needs one
  StandCheckOptions check;    // the stand check (with advice)
};

struct DesignTrial {
  std::string name;
  // the surface
  int surface_vertices = 0, surface_triangles = 0;  // as given
  bool repaired = false;       // the safe repairs changed it, or it was wrapped
  bool wrapped = false;
  std::string repair_note;     // what was done ("" : nothing needed)
  // the mesh
  TetMesh mesh;
  int nodes = 0, tets = 0;
  // the rig
  RigResult rig;
  int legs = 0, cables = 0, motors = 0;
  bool along_length = false;
  std::string rig_error;       // when no cables could be suggested (the check then runs on the bare body)
  // the check, on the rigged robot
  RobotSpec spec;              // as checked
  StandReport check;
  // the advice applied once (apply_stand_advice) and the robot checked again without advice
  bool advice_applied = false;
  Stance verdict_after = Stance::kStands;
  std::string after_description;
  // seconds
  double seconds_mesh = 0, seconds_rig = 0, seconds_check = 0, seconds_after = 0, seconds = 0;
};

// Errors: the surface cannot be repaired or meshed (the message says why), the spec does
// not compile, or cancelled.
Result<DesignTrial> try_design(const std::string& name, const SurfaceMesh& surface, const DesignTrialOptions& options = {});

}  // namespace sinew
