// Contact and size kept through meshing (mesh/placement.cpp, and the simplifier keeping
// the lowest level and the extremes): a fitted, grounded body meshed at a node budget has
// every foot on the ground and its fitted length.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "mesh/mesh_io.hpp"
#include "mesh/placement.hpp"
#include "mesh/primitives.hpp"
#include "mesh/wrap.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

// the lowest boundary node within `radius` sideways of a point [m]
double lowest_near(const TetMesh& m, const Eigen::Vector3d& p, double radius) {
  const RowMatrixX3i b = boundary_triangles(m);
  double lowest = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < b.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::RowVector3d x = m.nodes.row(b(f, k));
      if (std::hypot(x.x() - p.x(), x.z() - p.z()) <= radius) lowest = std::min(lowest, x.y());
    }
  return lowest;
}

// the quadruped as `mesh --fit-length 0.13 --on-ground --repair` makes it: placed, wrapped, placed again
struct Placed {
  SurfaceMesh imported, wrapped;
};
const Placed& quadruped() {
  static const Placed p = [] {
    Placed out;
    const SurfaceMesh parts = test::quadruped_parts();
    out.imported = placed(parts, place_surface(parts, fit_scale(parts, 0.13), true));
    Result<SurfaceMesh> w = wrap_surface(out.imported);
    if (!w) throw std::runtime_error(w.error().message);
    out.wrapped = placed(*w, place_surface(*w, fit_scale(*w, 0.13), true));
    return out;
  }();
  return p;
}

TEST(GroundRegions, FindsTheFourFeet) {
  const auto regions = ground_regions(quadruped().imported, 1e-4);
  ASSERT_EQ(regions.size(), 4u);
  for (const auto& r : regions)
    for (int v : r) EXPECT_LE(quadruped().imported.vertices(v, 1), 1e-4);
}

// the four feet touch the ground after simplification and TetGen, and the body keeps its
// 13 cm: the simplifier keeps its lowest level and its extremes, keep_placement the rest
TEST(KeepPlacement, FeetTouchAndTheFittedLengthStaysThroughMeshingAtABudget) {
  const Placed& q = quadruped();
  const auto feet = ground_regions(q.imported, 1e-4);
  ASSERT_EQ(feet.size(), 4u);
  TetrahedralizeOptions o;
  o.max_nodes = 500;
  TetrahedralizeReport trep;
  Result<TetMesh> tets = tetrahedralize(q.wrapped, o, &trep);
  ASSERT_TRUE(tets.ok()) << tets.error().message;
  ASSERT_LT(trep.simplified_vertices, trep.surface_vertices) << "the budget simplifies the surface";
  // through the simplifier and TetGen alone: every foot on the ground, the length kept
  for (const auto& foot : feet) {
    const Eigen::Vector3d p = q.imported.vertices.row(foot[0]).transpose();
    EXPECT_LT(lowest_near(*tets, p, 0.0015), 2e-4) << "foot at " << p.transpose() << " before keep_placement";
  }
  EXPECT_NEAR(std::max(tets->nodes.col(0).maxCoeff() - tets->nodes.col(0).minCoeff(),
                       tets->nodes.col(2).maxCoeff() - tets->nodes.col(2).minCoeff()),
              0.13, 0.01 * 0.13);
  PlacementReport rep;
  keep_placement(*tets, q.imported, PlacementOptions{}, &rep);
  ASSERT_EQ(rep.regions.size(), 4u);
  for (const auto& foot : feet) {
    const Eigen::Vector3d p = q.imported.vertices.row(foot[0]).transpose();
    EXPECT_LE(lowest_near(*tets, p, 0.0015), 1e-4) << "foot at " << p.transpose();
  }
  for (const auto& r : rep.regions) EXPECT_LE(r.height_after, 1e-4);
  EXPECT_NEAR(rep.length_after, 0.13, 1e-3 * 0.13);
  EXPECT_NEAR(tets->nodes.col(1).minCoeff(), 0.0, 1e-12);
  EXPECT_EQ(analyze_tets(*tets).inverted_or_flat, 0);
}

// a body meshed a little short and lifted off the ground: put back at the surface's length,
// its lowest nodes on the ground
TEST(KeepPlacement, ScalesBackAndSnapsALiftedRegion) {
  TetMesh box = make_box_tets({0.1, 0.02, 0.04}, 10, 2, 4, {-0.05, 0, -0.02});
  SurfaceMesh reference;
  reference.vertices = box.nodes;
  reference.triangles = boundary_triangles(box);
  // shorter by 3%, and one bottom corner lifted 0.5 mm (the rest 0.2 mm)
  for (Eigen::Index i = 0; i < box.nodes.rows(); ++i) {
    box.nodes.row(i) *= 0.97;
    box.nodes(i, 1) += 0.0002;
  }
  PlacementReport rep;
  keep_placement(box, reference, PlacementOptions{}, &rep);
  EXPECT_NEAR(rep.length_before, 0.097, 1e-9);
  EXPECT_NEAR(rep.length_after, 0.1, 1e-9);
  ASSERT_EQ(rep.regions.size(), 1u) << "the bottom face is one region";
  EXPECT_LE(rep.regions[0].height_after, 1e-9);
  EXPECT_NEAR(box.nodes.col(1).minCoeff(), 0.0, 1e-12);
  EXPECT_EQ(analyze_tets(box).inverted_or_flat, 0);
}

}  // namespace
}  // namespace sinew
