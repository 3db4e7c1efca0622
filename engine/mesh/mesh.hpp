#pragma once
// Plain mesh containers, libigl style: Eigen arrays with documented shapes.
// Units are metres once a mesh is inside the engine.
#include <Eigen/Core>

namespace sinew {

using RowMatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrixX4i = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;

// a triangle surface
struct SurfaceMesh {
  RowMatrixX3d vertices;   // #V by 3 positions [m]
  RowMatrixX3i triangles;  // #F by 3 vertex indices, counter-clockwise seen from outside
};

// a tetrahedral volume mesh
struct TetMesh {
  RowMatrixX3d nodes;  // #N by 3 positions [m]
  RowMatrixX4i tets;   // #T by 4 node indices, positively oriented (det[x1-x0, x2-x0, x3-x0] > 0)
};

}  // namespace sinew
