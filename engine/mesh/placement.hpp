#pragma once
// Contact and size kept through meshing (placement.cpp).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace sinew {

// Contact and size kept through meshing: `reference` is the surface before meshing (placed on
// the ground, y = 0, when on_ground). The mesh is scaled back to the reference's longest
// horizontal extent, and each region of the reference on the ground (its points within
// ground_tolerance of y = 0) gets its lowest boundary node back onto the ground (the lowest
// one nearby moved down, never inverting a tet); then the mesh is put back on the ground.
struct PlacementReport {
  double length_before = 0, length_after = 0, reference_length = 0;  // [m] longest horizontal extent
  struct Region {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // of the region's points on the ground [m]
    double height_before = 0, height_after = 0;        // of its lowest node nearby [m]; inf: none found
  };
  std::vector<Region> regions;
  std::string summary() const;
};
struct PlacementOptions {
  bool on_ground = true;           // keep the ground contact (else only the length)
  double ground_tolerance = 1e-4;  // [m] a reference point this close to y = 0 is on the ground
  double max_snap = 0.0;           // [m] the farthest a node moves down to reach the ground; 0: 2% of the height
};
void keep_placement(TetMesh& mesh, const SurfaceMesh& reference, const PlacementOptions& options = {},
                    PlacementReport* report = nullptr);
// the regions of a surface on the ground: its vertices within `tolerance` of y = 0, grouped
// by surface edges and by nearness (closer than 1% of the diagonal); one list of vertices each
std::vector<std::vector<int>> ground_regions(const SurfaceMesh& surface, double tolerance);

}  // namespace sinew
