#pragma once
// Triangle-triangle crossing tests over a uniform spatial grid (used by analyze_surface).
#include <Eigen/Core>

#include "mesh/mesh_io.hpp"

namespace sinew::detail {

// true if triangles (a0, a1, a2) and (b0, b1, b2) cross or touch; for triangles that
// share no vertex (callers skip neighbours). Coplanar pairs count when they overlap or touch;
// a degenerate triangle crosses nothing (it is reported elsewhere). Decided with exact
// predicates (CGAL, in wrap.cpp): the floating-point test before it took faces coplanar but
// for round-off (a flat or cylindrical strip turned off the axes) for crossings.
bool triangles_intersect(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& a2,
                         const Eigen::Vector3d& b0, const Eigen::Vector3d& b1, const Eigen::Vector3d& b2);

// fills the self_intersection fields of report
void find_self_intersections(const SurfaceMesh& surface, const SurfaceCheckOptions& options, SurfaceReport& report);

}  // namespace sinew::detail
