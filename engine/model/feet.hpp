#pragma once
// Feet: the patches of the body's surface that touch the ground (y = 0) in a given
// state, found as edge-connected groups of surface nodes within a tolerance of the
// ground. The stand check reads them on the settled state (contact areas, the support
// polygon); rigging reads them on the rest shape (which legs to cable).
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace sinew {

struct Foot {
  std::vector<int> nodes;                          // surface nodes of the patch, sorted
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // mean of its nodes' positions [m]
  // the patch's share of the surface projected onto the ground: each node carries a third
  // of the xz-projected area of the surface triangles around it [m^2]
  double area = 0.0;
  Eigen::Vector2d min_xz = Eigen::Vector2d::Zero(), max_xz = Eigen::Vector2d::Zero();  // [m]
  double lowest = 0.0;                             // the lowest node's height [m]
};

// the feet on positions x (3N), largest area first. A node is on the ground when its
// height is at most `tolerance` [m]; nodes joined by a surface edge belong to one foot.
std::vector<Foot> find_feet(const RowMatrixX3i& surface, const Eigen::VectorXd& x, double tolerance);

// how close to the ground a node of a rest shape `height` [m] tall is on it: 1% of the
// height, at least 0.5 mm (meshing leaves a sole a little uneven). The stand check, the
// motor assembly's place and the rig all read the rest shape's feet with it.
double rest_foot_tolerance(double height);
// how far up a patch of a rest shape `height` [m] tall is still a foot it lands on when it
// settles: 5% of the height, at least 2 mm (meshing, a scan or a hand-made model leaves the
// soles of a design a millimetre or two apart in height)
double lifted_foot_tolerance(double height);
// the feet of a rest shape: positions X (3N) measured from its lowest point (y = 0 there),
// the patches within rest_foot_tolerance of the ground, and (with `lifted`) after them the
// patches within lifted_foot_tolerance that touch none of those (a foot's `lowest` says how
// far up it is)
std::vector<Foot> rest_feet(const RowMatrixX3i& surface, const Eigen::VectorXd& X, bool lifted = true);

// each surface node's third of the xz-projected area of its triangles (0 for inner nodes) [m^2]
Eigen::VectorXd projected_node_areas(const RowMatrixX3i& surface, const Eigen::VectorXd& x);

// the convex hull in the ground plane (x, z) of the given points, counter-clockwise seen
// from above; fewer than 3 points (or collinear ones) give what they span
std::vector<Eigen::Vector2d> convex_hull_xz(std::vector<Eigen::Vector2d> points);

// the signed distance from p to a convex polygon's boundary in the plane: > 0 inside (the
// margin to the nearest edge), < 0 outside (how far out). A polygon of one or two points
// is a point or a segment: everything is outside by its distance.
double support_margin(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p);

// where a motor assembly sits on a body: the highest nodes (up to 12) over the middle of the
// hull of its feet at rest (within a fifth of the body's length of the hull's centroid, and
// within `band` [m] below the highest of them). Not simply the highest nodes: an animal's are
// its head, and an assembly there tips it over. Empty when the body has no three-cornered support.
std::vector<int> assembly_nodes_over_feet(const RowMatrixX3d& nodes, const RowMatrixX3i& surface, double band);

// the centroid of a convex polygon in the ground plane (the mean of one or two points)
Eigen::Vector2d polygon_centroid(const std::vector<Eigen::Vector2d>& hull);

}  // namespace sinew
