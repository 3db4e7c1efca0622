#pragma once
// Point and ray queries on a triangle surface given by node positions and
// triangles: how cable points are bound to the body (closest point) and how the
// editor picks the surface under the mouse (ray cast).
#include <array>
#include <optional>

#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace sinew {

struct SurfacePoint {
  int triangle = -1;
  std::array<double, 3> barycentric{0, 0, 0};
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double distance = 0;  // from the query point, or along the ray
};

// closest point on triangle (a, b, c) to p, with its barycentric coordinates
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c, std::array<double, 3>& bary);

// the closest surface point to p (brute force over triangles)
SurfacePoint closest_surface_point(const RowMatrixX3d& nodes, const RowMatrixX3i& triangles, const Eigen::Vector3d& p);

// the first surface hit by the ray origin + t dir, t > 0 (Moller-Trumbore), if any
std::optional<SurfacePoint> ray_cast_surface(const RowMatrixX3d& nodes, const RowMatrixX3i& triangles,
                                             const Eigen::Vector3d& origin, const Eigen::Vector3d& dir);

// position of a surface point on deformed positions x (3N)
Eigen::Vector3d surface_point_position(const RowMatrixX3i& triangles, int triangle, const std::array<double, 3>& bary,
                                       const Eigen::VectorXd& x);

}  // namespace sinew
