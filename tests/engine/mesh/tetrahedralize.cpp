#include <gtest/gtest.h>

#include <vector>

#include "mesh/mesh_io.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

using test::box_surface;

// every tet positive, every node used, volume equal to the surface's
void expect_valid_mesh(const TetMesh& m, double surface_volume) {
  ASSERT_GT(m.tets.rows(), 0);
  std::vector<int> uses(static_cast<size_t>(m.nodes.rows()), 0);
  double total = 0;
  for (Eigen::Index t = 0; t < m.tets.rows(); ++t) {
    const double v = test::tet_volume(m, t);
    EXPECT_GT(v, 0.0) << "tet " << t;
    total += v;
    for (int k = 0; k < 4; ++k) {
      ASSERT_GE(m.tets(t, k), 0);
      ASSERT_LT(m.tets(t, k), m.nodes.rows());
      ++uses[static_cast<size_t>(m.tets(t, k))];
    }
  }
  for (size_t i = 0; i < uses.size(); ++i) EXPECT_GT(uses[i], 0) << "node " << i << " is unused";
  EXPECT_NEAR(total, surface_volume, 1e-9 * surface_volume);
}

TEST(Tetrahedralize, CubeGivesPositiveTetsWithTheCubeVolume) {
  auto m = tetrahedralize(box_surface());
  ASSERT_TRUE(m.ok()) << m.error().message;
  expect_valid_mesh(*m, 1.0);
  EXPECT_GE(m->nodes.rows(), 8);
}

TEST(Tetrahedralize, SphereGivesPositiveTetsWithTheSurfaceVolume) {
  const auto sphere = test::icosphere(3, 0.05);
  const double volume = analyze_surface(sphere).signed_volume;
  auto m = tetrahedralize(sphere);
  ASSERT_TRUE(m.ok()) << m.error().message;
  expect_valid_mesh(*m, volume);
  EXPECT_GT(m->nodes.rows(), sphere.vertices.rows());
  EXPECT_EQ(analyze_tets(*m).inverted_or_flat, 0);
}

TEST(Tetrahedralize, MaxVolumeIncreasesTetCount) {
  const auto sphere = test::icosphere(2);
  auto coarse = tetrahedralize(sphere);
  auto fine = tetrahedralize(sphere, {.max_volume = 0.001});
  ASSERT_TRUE(coarse.ok()) << coarse.error().message;
  ASSERT_TRUE(fine.ok()) << fine.error().message;
  EXPECT_GT(fine->tets.rows(), 2 * coarse->tets.rows());
  const auto q = analyze_tets(*fine);
  // TetGen treats -a as a target, not a strict bound: a few tets end up slightly larger
  EXPECT_LT(q.max_volume, 0.002);
  EXPECT_LT(q.total_volume / static_cast<double>(q.tets), 0.001);
  expect_valid_mesh(*fine, analyze_surface(sphere).signed_volume);
}

// the node budget: a fine surface is simplified and meshed within it, a coarse one is
// filled up towards it (the volume bound), and the report says what was done
TEST(Tetrahedralize, NodeBudgetIsMetOnAFineSurface) {
  const auto sphere = test::icosphere(4, 0.05);  // 2,562 surface vertices: unbounded it is far over 600
  TetrahedralizeOptions o;
  auto unbounded = tetrahedralize(sphere, o);
  ASSERT_TRUE(unbounded.ok()) << unbounded.error().message;
  ASSERT_GT(unbounded->nodes.rows(), 2000);
  o.max_nodes = 600;
  TetrahedralizeReport rep;
  auto m = tetrahedralize(sphere, o, &rep);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_LE(m->nodes.rows(), 600);
  EXPECT_GE(m->nodes.rows(), 510) << "within the budget and near it (85%)";
  EXPECT_EQ(rep.surface_vertices, 2562);
  EXPECT_LE(rep.simplified_vertices, 300);
  // no slivers: the simplified surface is relaxed and kept, the inside refined to the quality bound
  const TetQuality quality = analyze_tets(*m);
  EXPECT_GT(quality.min_dihedral_deg, 5.0) << quality.summary();
  EXPECT_LT(quality.worst_radius_edge_ratio, 4.0) << quality.summary();
  EXPECT_NE(rep.summary().find("simplified"), std::string::npos) << rep.summary();
  const double volume = analyze_surface(sphere).signed_volume;
  EXPECT_NEAR(analyze_tets(*m).total_volume, volume, 0.03 * volume);
  EXPECT_EQ(analyze_tets(*m).inverted_or_flat, 0);
  std::printf("budget 600: %d nodes, %d tets; %s\n", int(m->nodes.rows()), int(m->tets.rows()), rep.summary().c_str());
}

TEST(Tetrahedralize, NodeBudgetFillsACoarseSurface) {
  TetrahedralizeOptions o;
  o.max_nodes = 500;
  TetrahedralizeReport rep;
  auto m = tetrahedralize(test::icosphere(2, 0.05), o, &rep);  // 162 surface vertices
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_LE(m->nodes.rows(), 500);
  EXPECT_GE(m->nodes.rows(), 375) << "filled up to near the budget (within 25% below it)";
  EXPECT_EQ(rep.simplified_vertices, rep.surface_vertices);
  o.max_nodes = 3;
  EXPECT_FALSE(tetrahedralize(test::icosphere(2, 0.05), o).ok());
}

// a fine, elongated surface (an ellipsoid 3:1:1, 2,562 vertices): the budget is met near
// its target at every size, without slivers (the quadruped of the editor's GUI test is
// measured the same way in the mesh command: README)
TEST(Tetrahedralize, NodeBudgetLandsNearItsTargetOnAnElongatedBody) {
  SurfaceMesh body = test::icosphere(4, 0.02);
  body.vertices.col(0) *= 3.0;
  for (int budget : {300, 700, 1500}) {
    TetrahedralizeOptions o;
    o.max_nodes = budget;
    TetrahedralizeReport rep;
    auto m = tetrahedralize(body, o, &rep);
    ASSERT_TRUE(m.ok()) << m.error().message;
    const int nodes = static_cast<int>(m->nodes.rows());
    EXPECT_LE(nodes, budget);
    EXPECT_GE(nodes, 0.75 * budget) << rep.summary();
    const TetQuality q = analyze_tets(*m);
    EXPECT_GT(q.min_dihedral_deg, 5.0) << "budget " << budget << ": " << q.summary();
    EXPECT_EQ(q.inverted_or_flat, 0);
    std::printf("ellipsoid, budget %d: %d nodes, min dihedral %.1f deg, radius/edge <= %.2f; %s\n", budget, nodes,
                q.min_dihedral_deg, q.worst_radius_edge_ratio, rep.summary().c_str());
  }
}

TEST(Tetrahedralize, MinDihedralBoundReachesTetGenAndIsChecked) {
  const auto sphere = test::icosphere(2, 0.05);
  TetrahedralizeReport rep;
  TetrahedralizeOptions o;
  o.min_dihedral_deg = 12;
  o.max_nodes = 400;
  auto m = tetrahedralize(sphere, o, &rep);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_NE(rep.switches.find("q1.414/12"), std::string::npos) << rep.switches;
  o.max_nodes = 0;
  o.min_dihedral_deg = 45;
  auto bad = tetrahedralize(sphere, o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("min_dihedral_deg"), std::string::npos) << bad.error().message;
}

TEST(Tetrahedralize, ScientificNotationVolumeBoundWorks) {
  // a tiny part in metres: the bound is far below 1e-4 and must still reach TetGen
  const auto cube = box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.01));
  auto m = tetrahedralize(cube, {.max_volume = 1e-8});
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_LT(analyze_tets(*m).max_volume, 2e-8);
  EXPECT_GE(m->tets.rows(), 100);
  expect_valid_mesh(*m, 1e-6);
}

TEST(Tetrahedralize, KeepSurfaceKeepsTheInputTriangles) {
  const auto sphere = test::icosphere(2);
  auto m = tetrahedralize(sphere, {.max_volume = 0.01, .keep_surface = true});
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(boundary_triangles(*m).rows(), sphere.triangles.rows());
  expect_valid_mesh(*m, analyze_surface(sphere).signed_volume);
}

TEST(Tetrahedralize, InsideOutSurfaceIsRepaired) {
  auto m = tetrahedralize(test::flipped(box_surface()));
  ASSERT_TRUE(m.ok()) << m.error().message;
  expect_valid_mesh(*m, 1.0);
}

TEST(Tetrahedralize, OpenSurfaceIsRefused) {
  auto s = box_surface();
  s.triangles.conservativeResize(10, 3);
  auto m = tetrahedralize(s);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
  EXPECT_NE(m.error().message.find("4 open edges"), std::string::npos) << m.error().message;
}

TEST(Tetrahedralize, NonManifoldSurfaceIsRefused) {
  // two cubes sharing one edge
  const auto s = test::merged(box_surface(), box_surface(Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(2, 2, 1)));
  // weld the shared edge: vertices (1,1,0) and (1,1,1) of the second cube are 3 and 7 of the first
  SurfaceMesh w = s;
  for (Eigen::Index f = 0; f < w.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      if (w.triangles(f, k) == 8 + 0) w.triangles(f, k) = 3;
      if (w.triangles(f, k) == 8 + 4) w.triangles(f, k) = 7;
    }
  ASSERT_GT(analyze_surface(w).non_manifold_edges, 0);
  auto m = tetrahedralize(w);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
  EXPECT_NE(m.error().message.find("non-manifold"), std::string::npos) << m.error().message;
}

TEST(Tetrahedralize, InconsistentOrientationIsRefused) {
  auto s = box_surface();
  std::swap(s.triangles(5, 1), s.triangles(5, 2));
  auto m = tetrahedralize(s);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("3 inconsistently oriented edges"), std::string::npos) << m.error().message;
}

TEST(Tetrahedralize, ZeroVolumeSurfaceIsRefused) {
  // a double-sided triangle: closed and consistent, but flat
  SurfaceMesh s;
  s.vertices.resize(3, 3);
  s.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  s.triangles.resize(2, 3);
  s.triangles << 0, 1, 2, 0, 2, 1;
  ASSERT_TRUE(analyze_surface(s).closed);
  auto m = tetrahedralize(s);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
  EXPECT_NE(m.error().message.find("no volume"), std::string::npos) << m.error().message;
}

TEST(Tetrahedralize, EmptySurfaceIsRefused) {
  auto m = tetrahedralize(SurfaceMesh{});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
}

TEST(Tetrahedralize, InvalidOptionsAreRefused) {
  auto a = tetrahedralize(box_surface(), {.max_radius_edge_ratio = 0.5});
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().code, ErrorCode::kInvalidInput);
  auto b = tetrahedralize(box_surface(), {.max_volume = -1.0});
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::kInvalidInput);
}

TEST(Tetrahedralize, SelfIntersectionIsAnErrorAndLaterMeshingStillWorks) {
  // two overlapping cubes in one mesh: each is closed and outward, together they intersect
  const auto s = test::merged(box_surface(), box_surface(Eigen::Vector3d::Constant(0.5), Eigen::Vector3d::Constant(1.5)));
  const auto r = analyze_surface(s);
  ASSERT_TRUE(r.closed);
  ASSERT_TRUE(r.outward);
  for (int attempt = 0; attempt < 2; ++attempt) {
    auto m = tetrahedralize(s);
    ASSERT_FALSE(m.ok());
    EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
    EXPECT_NE(m.error().message.find("intersects itself"), std::string::npos) << m.error().message;
  }
  auto good = tetrahedralize(test::icosphere(2));
  ASSERT_TRUE(good.ok()) << good.error().message;
  expect_valid_mesh(*good, analyze_surface(test::icosphere(2)).signed_volume);
}

}  // namespace
}  // namespace sinew
