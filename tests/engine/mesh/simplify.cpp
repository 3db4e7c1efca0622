// Surface simplification (mesh/simplify.cpp): closed stays closed, the shape is kept.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "mesh/mesh_io.hpp"
#include "mesh/wrap.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

TEST(SimplifySurface, AFineSphereKeepsItsShapeAndStaysAClosedSolid) {
  const SurfaceMesh sphere = test::icosphere(4, 0.05);  // 2,562 vertices
  const double volume = analyze_surface(sphere).signed_volume;
  SimplifyReport rep;
  const SurfaceMesh s = simplify_surface(sphere, 300, &rep);
  EXPECT_EQ(rep.vertices_before, 2562);
  EXPECT_EQ(rep.vertices_after, s.vertices.rows());
  EXPECT_LE(s.vertices.rows(), 300);
  EXPECT_GT(s.vertices.rows(), 250) << "it stops at the target";
  const SurfaceReport r = analyze_surface(s);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.outward);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_EQ(r.degenerate_triangles, 0);
  EXPECT_EQ(r.self_intersections, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(2 * s.vertices.rows() - 4, s.triangles.rows()) << "a closed genus-0 surface: F = 2V - 4";
  EXPECT_NEAR(r.signed_volume, volume, 0.03 * volume);
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    EXPECT_NEAR(s.vertices.row(i).norm(), 0.05, 0.05 * 0.02) << "vertex " << i << " left the sphere";
  // and it meshes
  auto tets = tetrahedralize(s);
  ASSERT_TRUE(tets.ok()) << tets.error().message;
}

// relaxing a simplified surface: the same vertices, better shaped triangles, still on the shape
TEST(SimplifySurface, RelaxingImprovesTheTrianglesAndKeepsTheShape) {
  const SurfaceMesh sphere = test::icosphere(4, 0.05);
  const SurfaceMesh s = simplify_surface(sphere, 300);
  const SurfaceMesh r = relax_surface(s, sphere, 10);
  ASSERT_EQ(r.vertices.rows(), s.vertices.rows());
  ASSERT_EQ(r.triangles.rows(), s.triangles.rows());
  const auto smallest_angle = [](const SurfaceMesh& m) {
    double worst = 180;
    for (Eigen::Index f = 0; f < m.triangles.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d a = m.vertices.row(m.triangles(f, k)), b = m.vertices.row(m.triangles(f, (k + 1) % 3)),
                              c = m.vertices.row(m.triangles(f, (k + 2) % 3));
        worst = std::min(worst, std::acos((b - a).normalized().dot((c - a).normalized())) * 180 / 3.14159265358979);
      }
    return worst;
  };
  EXPECT_GT(smallest_angle(r), smallest_angle(s));
  EXPECT_GT(smallest_angle(r), 20.0);
  const SurfaceReport rep = analyze_surface(r);
  EXPECT_TRUE(rep.closed);
  EXPECT_TRUE(rep.outward);
  EXPECT_EQ(rep.self_intersections, 0);
  for (Eigen::Index i = 0; i < r.vertices.rows(); ++i)
    EXPECT_NEAR(r.vertices.row(i).norm(), 0.05, 0.05 * 0.02) << "vertex " << i << " left the sphere";
  std::printf("smallest triangle angle %.1f deg simplified, %.1f relaxed\n", smallest_angle(s), smallest_angle(r));
  // an open surface is returned as it is
  SurfaceMesh open = s;
  open.triangles.conservativeResize(open.triangles.rows() - 1, 3);
  EXPECT_TRUE(relax_surface(open, sphere).vertices.isApprox(open.vertices));
}

TEST(SimplifySurface, AnOpenOrSmallSurfaceIsReturnedUnchanged) {
  const SurfaceMesh sphere = test::icosphere(2, 1.0);
  SurfaceMesh open = sphere;
  open.triangles.conservativeResize(open.triangles.rows() - 1, 3);
  EXPECT_EQ(simplify_surface(open, 20).triangles.rows(), open.triangles.rows());
  EXPECT_EQ(simplify_surface(sphere, 1000).vertices.rows(), sphere.vertices.rows());
}

TEST(SimplifySurface, ATetrahedronCannotBeFoldedFlat) {
  SurfaceMesh t;
  t.vertices.resize(4, 3);
  t.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  t.triangles.resize(4, 3);
  t.triangles << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  ASSERT_TRUE(analyze_surface(t).outward);
  const SurfaceMesh s = simplify_surface(t, 1);
  EXPECT_EQ(s.vertices.rows(), 4);
  EXPECT_TRUE(analyze_surface(s).closed);
}

// thin legs a few millimetres apart, simplified to the surface budgets of node budgets from
// 300 to 2,000: never a surface that crosses itself (coarse faces of neighbouring legs would
// cross; the vertices around such a crossing are kept). The lowest level and the length stay.
TEST(SimplifySurface, ABudgetSweepOverThinLegsNeverCrossesAndKeepsTheFeetAndTheLength) {
  const SurfaceMesh parts = test::quadruped_parts(3, 0.004);
  const Result<SurfaceMesh> w = wrap_surface(placed(parts, place_surface(parts, fit_scale(parts, 0.13), true)));
  ASSERT_TRUE(w.ok()) << w.error().message;
  const SurfaceMesh body = placed(*w, place_surface(*w, 1.0, true));
  ASSERT_EQ(analyze_surface(body).self_intersections, 0);
  const double length = horizontal_extent(body);
  int redone = 0;
  for (int budget : {300, 400, 500, 600, 650, 700, 750, 1000, 1500, 2000}) {
    SimplifyReport rep;
    const SurfaceMesh s = simplify_surface(body, budget / 2, &rep);
    const SurfaceReport r = analyze_surface(s);
    EXPECT_TRUE(r.closed) << "budget " << budget;
    EXPECT_TRUE(r.self_intersections_checked) << "budget " << budget;
    EXPECT_EQ(r.self_intersections, 0) << "budget " << budget << ": " << s.vertices.rows() << " vertices";
    EXPECT_FALSE(rep.crossing) << "budget " << budget;
    EXPECT_LE(s.vertices.rows(), budget / 2 + rep.kept_for_crossings + 8) << "budget " << budget;
    EXPECT_DOUBLE_EQ(horizontal_extent(s), length) << "budget " << budget << ": the extremes stay";
    EXPECT_DOUBLE_EQ(s.vertices.col(1).minCoeff(), 0.0) << "budget " << budget;
    redone += rep.rounds > 1;
  }
  std::printf("%d of 10 budgets simplified again around a crossing\n", redone);
}

// a blocky animal turned about the vertical, meshed at every budget from 300 to 2,000: its
// simplified surfaces never cross (its flat faces, coplanar to round-off after the turn,
// were taken for crossings, and TetGen was refused at 500, 700, 900-1,100 nodes)
TEST(SimplifySurface, ATurnedBlockyAnimalMeshesAtEveryBudget) {
  const SurfaceMesh body = test::turned_block_quadruped();
  const SurfaceReport in = analyze_surface(body);
  ASSERT_TRUE(in.closed);
  ASSERT_EQ(in.self_intersections, 0) << "flat faces are not crossings";
  for (int budget = 300; budget <= 2000; budget += 100) {
    SimplifyReport rep;
    const SurfaceMesh s = simplify_surface(body, budget / 2, &rep);
    const SurfaceReport r = analyze_surface(s);
    EXPECT_TRUE(r.closed) << "budget " << budget;
    EXPECT_EQ(r.self_intersections, 0) << "budget " << budget;
    EXPECT_FALSE(rep.crossing) << "budget " << budget;
  }
  for (int budget : {500, 700, 1000}) {
    TetrahedralizeOptions o;
    o.max_nodes = budget;
    const Result<TetMesh> tets = tetrahedralize(body, o);
    ASSERT_TRUE(tets.ok()) << "budget " << budget << ": " << tets.error().message;
    EXPECT_LE(tets->nodes.rows(), budget);
  }
}

}  // namespace
}  // namespace sinew
