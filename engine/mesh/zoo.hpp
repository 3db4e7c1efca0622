#pragma once
// The zoo: designs nobody tuned, generated as surfaces, for the stand check's and the
// rig's bench (`sinew_bench --only zoo`) and tests. Each is an implicit solid, a smooth
// union of capsules, rounded boxes and ellipsoids (a signed distance, negative inside),
// contoured by marching tetrahedra on a grid turned against the shape (the Kuhn split
// of each cube, so neighbouring cubes agree and the surface is closed and manifold; the
// turn keeps flat faces of the shape off the grid planes, where pieces of neighbouring
// cubes would be coplanar). Unit-less, about one unit long, y up, facing +x: import
// scales them (fit to a length, put on the ground) as it does a file.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace sinew {

using ImplicitSolid = std::function<double(const Eigen::Vector3d&)>;  // < 0 inside

// the zero set of `solid` inside the box [lo, hi], on a grid of cubes of side `cell`, turned
// by `turn_rad` about the axis (1, 2, 3); closed and outward when the solid stays inside the box
SurfaceMesh contour_solid(const ImplicitSolid& solid, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell,
                          double turn_rad = 0.3);

// the pieces the zoo is built from (signed distances, approximately, < 0 inside)
double capsule_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);
double rounded_box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
                            double rounding);
double ellipsoid_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& centre, const Eigen::Vector3d& radii);
double smooth_min(double a, double b, double blend);  // the union of two solids, blended within `blend`

struct ZooDesign {
  std::string name;          // "quadruped-long", "hexapod", ...
  std::string description;   // what it is, one line
  ImplicitSolid solid;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(-1), hi = Eigen::Vector3d::Constant(1);  // it lies inside
  bool may_not_stand = false;  // built to be hard to stand (its load off its feet): advice must fix it
};

// the generated designs: quadrupeds long and short, wide and narrow, thin- and
// thick-legged, one with a heavy head; a hexapod, a radial starfish (5 arms), an
// inchworm (an arched body on two feet) and a biped on wide feet
std::vector<ZooDesign> zoo_designs();
// one of them by name (nullptr: none)
const ZooDesign* find_zoo_design(const std::vector<ZooDesign>& zoo, const std::string& name);
// its surface, with cells of `cell_fraction` of its longest extent, its soles cut flat (a cast
// robot's are: it is cast on a flat plate) a little above y = 0
SurfaceMesh zoo_surface(const ZooDesign& design, double cell_fraction = 0.02);

}  // namespace sinew
