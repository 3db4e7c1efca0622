#pragma once
// Structured meshes built in code: boxes for tests and benchmarks, and voxel
// shapes (unions of grid cells) from which the shipped robots are generated.
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace sinew {

// a box [origin, origin + size] split into nx*ny*nz cubes of 6 tets each (Kuhn
// subdivision, conforming across cells); node (i,j,k) has index i + (nx+1)(j + (ny+1)k)
TetMesh make_box_tets(const Eigen::Vector3d& size, int nx, int ny, int nz,
                      const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

// occupancy grid of cubic cells; the closed, outward, manifold boundary of the
// union of filled cells (two triangles per exposed cell face). Cells touching
// only along an edge or a corner would make it non-manifold: callers avoid them.
struct VoxelShape {
  int nx = 0, ny = 0, nz = 0;
  double cell = 0.01;                     // [m]
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<char> filled;               // nx*ny*nz, index i + nx (j + ny k)
  bool at(int i, int j, int k) const;
  void set(int i, int j, int k, bool value = true);
};
SurfaceMesh voxel_surface(const VoxelShape& shape);

}  // namespace sinew
