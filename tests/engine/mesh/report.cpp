#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numbers>
#include <vector>

#include "mesh/mesh_io.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

using test::box_surface;

TEST(AnalyzeSurface, ClosedCube) {
  const auto r = analyze_surface(box_surface(Eigen::Vector3d(-1, 2, 3), Eigen::Vector3d(1, 3, 6)));
  EXPECT_EQ(r.vertices, 8);
  EXPECT_EQ(r.triangles, 12);
  EXPECT_EQ(r.degenerate_triangles, 0);
  EXPECT_EQ(r.open_edges, 0);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.outward);
  EXPECT_NEAR(r.signed_volume, 2.0 * 1.0 * 3.0, 1e-12);
  EXPECT_TRUE(r.bbox_min.isApprox(Eigen::Vector3d(-1, 2, 3)));
  EXPECT_TRUE(r.bbox_max.isApprox(Eigen::Vector3d(1, 3, 6)));
}

TEST(AnalyzeSurface, VolumeIsAccurateFarFromTheOrigin) {
  const auto r = analyze_surface(box_surface(Eigen::Vector3d(1e4, 1e4, 1e4), Eigen::Vector3d(1e4 + 1e-3, 1e4 + 1e-3, 1e4 + 1e-3)));
  EXPECT_NEAR(r.signed_volume, 1e-9, 1e-15);
}

TEST(AnalyzeSurface, IcosphereVolumeApproachesSphere) {
  const double sphere = 4.0 / 3.0 * std::numbers::pi * 8.0;
  const auto coarse = analyze_surface(test::icosphere(2, 2.0));
  const auto fine = analyze_surface(test::icosphere(4, 2.0));
  EXPECT_TRUE(fine.outward);
  EXPECT_EQ(fine.triangles, 20 * 256);
  EXPECT_EQ(fine.vertices, 10 * 256 + 2);
  EXPECT_LT(coarse.signed_volume, fine.signed_volume);  // inscribed polyhedra grow towards the sphere
  EXPECT_LT(fine.signed_volume, sphere);
  EXPECT_NEAR(fine.signed_volume, sphere, 0.005 * sphere);
}

TEST(AnalyzeSurface, OpenBoxDetected) {
  auto s = box_surface();
  // drop the two triangles of the top face
  RowMatrixX3i t(10, 3);
  t << s.triangles.topRows(2), s.triangles.bottomRows(8);
  s.triangles = t;
  const auto r = analyze_surface(s);
  EXPECT_EQ(r.open_edges, 4);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_FALSE(r.closed);
  EXPECT_FALSE(r.outward);
  EXPECT_NE(r.summary().find("4 open edges"), std::string::npos) << r.summary();
}

TEST(AnalyzeSurface, NonManifoldEdgeDetected) {
  auto s = box_surface();
  // a fin on the edge 0-1 of the cube: that edge now has three triangles
  s.vertices.conservativeResize(9, 3);
  s.vertices.row(8) << 0.5, -1.0, -1.0;
  s.triangles.conservativeResize(13, 3);
  s.triangles.row(12) << 0, 1, 8;
  const auto r = analyze_surface(s);
  EXPECT_EQ(r.non_manifold_edges, 1);
  EXPECT_EQ(r.open_edges, 2);
  EXPECT_FALSE(r.closed);
  EXPECT_NE(r.summary().find("non-manifold"), std::string::npos);
}

// the report lists the open and non-manifold edges it counts (the editor draws them)
TEST(AnalyzeSurface, ProblemEdgesAreListed) {
  EXPECT_TRUE(analyze_surface(box_surface()).problem_edges.empty());
  auto s = box_surface();
  s.vertices.conservativeResize(9, 3);
  s.vertices.row(8) << 0.5, -1.0, -1.0;
  s.triangles.conservativeResize(13, 3);
  s.triangles.row(12) << 0, 1, 8;
  const auto r = analyze_surface(s);
  ASSERT_EQ(static_cast<int>(r.problem_edges.size()), r.open_edges + r.non_manifold_edges);
  // the fin's edge 0-1 (three triangles) and its two free edges 0-8 and 1-8
  std::vector<std::array<int, 2>> edges = r.problem_edges;
  std::sort(edges.begin(), edges.end());
  EXPECT_EQ(edges, (std::vector<std::array<int, 2>>{{0, 1}, {0, 8}, {1, 8}}));
}

TEST(AnalyzeSurface, InsideOutDetected) {
  const auto r = analyze_surface(test::flipped(box_surface()));
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_FALSE(r.outward);
  EXPECT_NEAR(r.signed_volume, -1.0, 1e-12);
  EXPECT_NE(r.summary().find("inside out"), std::string::npos);
}

TEST(AnalyzeSurface, InconsistentOrientationDetected) {
  auto s = box_surface();
  std::swap(s.triangles(3, 1), s.triangles(3, 2));
  const auto r = analyze_surface(s);
  EXPECT_EQ(r.inconsistent_edges, 3);
  EXPECT_EQ(r.open_edges, 0);
  EXPECT_TRUE(r.closed);
  EXPECT_NE(r.summary().find("opposite orientation"), std::string::npos);
}

TEST(AnalyzeSurface, DegenerateTrianglesCounted) {
  auto s = box_surface();
  s.vertices.conservativeResize(9, 3);
  s.vertices.row(8) << 2, 0, 0;  // collinear with vertices 0 and 1
  s.triangles.conservativeResize(14, 3);
  s.triangles.row(12) << 0, 1, 8;  // zero area, distinct vertices
  s.triangles.row(13) << 2, 2, 3;  // repeated vertex
  const auto r = analyze_surface(s);
  EXPECT_EQ(r.degenerate_triangles, 2);
  EXPECT_NE(r.summary().find("degenerate"), std::string::npos);
}

TEST(AnalyzeSurface, EmptySurface) {
  const auto r = analyze_surface(SurfaceMesh{});
  EXPECT_EQ(r.vertices, 0);
  EXPECT_EQ(r.triangles, 0);
  EXPECT_FALSE(r.closed);
  EXPECT_FALSE(r.outward);
  EXPECT_NE(r.summary().find("empty"), std::string::npos);
}

}  // namespace
}  // namespace sinew
