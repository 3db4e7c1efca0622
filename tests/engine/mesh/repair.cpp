// Surface diagnosis (duplicates, parts, self-intersections, inside out, flat) and the
// safe repairs (welding, degenerate and duplicate faces, orientation).
#include <gtest/gtest.h>

#include <chrono>

#include "mesh/mesh_io.hpp"
#include "mesh/self_intersection.hpp"
#include "test_meshes.hpp"
#include "../test_speed.hpp"

namespace sinew {
namespace {

using Eigen::Vector3d;
using test::box_surface;

TEST(SelfIntersection, TriangleTestCases) {
  const Vector3d a0(0, 0, 0), a1(1, 0, 0), a2(0, 1, 0);
  // a triangle piercing the first one
  EXPECT_TRUE(detail::triangles_intersect(a0, a1, a2, {0.2, 0.2, -1}, {0.3, 0.2, 1}, {0.2, 0.3, 1}));
  // the same, moved away
  EXPECT_FALSE(detail::triangles_intersect(a0, a1, a2, {2.2, 0.2, -1}, {2.3, 0.2, 1}, {2.2, 0.3, 1}));
  // parallel, above
  EXPECT_FALSE(detail::triangles_intersect(a0, a1, a2, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}));
  // coplanar overlap and coplanar apart
  EXPECT_TRUE(detail::triangles_intersect(a0, a1, a2, {0.1, 0.1, 0}, {1.1, 0.1, 0}, {0.1, 1.1, 0}));
  EXPECT_FALSE(detail::triangles_intersect(a0, a1, a2, {2, 2, 0}, {3, 2, 0}, {2, 3, 0}));
  // in the plane's line but beside the triangle
  EXPECT_FALSE(detail::triangles_intersect(a0, a1, a2, {0.8, 0.8, -1}, {0.9, 0.8, 1}, {0.8, 0.9, 1}));
}

TEST(SurfaceReport, CleanSurfacesHaveNoIntersections) {
  for (const auto& s : {box_surface(), test::icosphere(3)}) {
    const auto r = analyze_surface(s);
    EXPECT_TRUE(r.self_intersections_checked);
    EXPECT_EQ(r.self_intersections, 0);
    EXPECT_EQ(r.duplicate_vertices, 0);
    EXPECT_EQ(r.duplicate_triangles, 0);
    EXPECT_EQ(r.components, 1);
    EXPECT_FALSE(r.inside_out);
    EXPECT_FALSE(r.zero_volume);
  }
}

TEST(SurfaceReport, OverlappingPartsAreCountedAsIntersecting) {
  const auto s = test::merged(box_surface(), box_surface(Vector3d::Constant(0.5), Vector3d::Constant(1.5)));
  const auto r = analyze_surface(s);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.components, 2);
  EXPECT_TRUE(r.self_intersections_checked);
  EXPECT_GT(r.self_intersections, 0);
  EXPECT_GE(r.first_intersection[0], 0);
  EXPECT_NE(r.summary().find("intersects itself"), std::string::npos) << r.summary();
  // separated parts do not intersect
  const auto apart = test::merged(box_surface(), box_surface(Vector3d::Constant(2), Vector3d::Constant(3)));
  EXPECT_EQ(analyze_surface(apart).self_intersections, 0);
}

TEST(SurfaceReport, DentedSphereIntersectsItself) {
  // push one vertex of a sphere through the far side
  auto s = test::icosphere(3);
  s.vertices.row(0) = -1.5 * s.vertices.row(0);
  const auto r = analyze_surface(s);
  EXPECT_GT(r.self_intersections, 0);
  auto m = tetrahedralize(s);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("intersects itself"), std::string::npos) << m.error().message;
}

TEST(SurfaceReport, IntersectionSearchIsBoundedOnLargeSurfaces) {
  const auto s = test::icosphere(6);  // 81,920 triangles
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = analyze_surface(s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(r.self_intersections_checked);
  EXPECT_EQ(r.self_intersections, 0);
  EXPECT_LT(seconds, 10.0 * testing::slowness());  // about 0.2 s in Release
  // a tiny budget leaves the check incomplete, and says so
  const auto partial = analyze_surface(s, {.max_pair_tests = 10});
  EXPECT_FALSE(partial.self_intersections_checked);
  EXPECT_NE(partial.summary().find("not checked"), std::string::npos);
}

TEST(SurfaceReport, InsideOutAndFlatAreDiagnosed) {
  EXPECT_TRUE(analyze_surface(test::flipped(box_surface())).inside_out);
  SurfaceMesh flat;
  flat.vertices.resize(3, 3);
  flat.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  flat.triangles.resize(2, 3);
  flat.triangles << 0, 1, 2, 0, 2, 1;
  const auto r = analyze_surface(flat);
  EXPECT_TRUE(r.zero_volume);
  EXPECT_EQ(r.duplicate_triangles, 1);
}

// a box whose faces were exported separately: every corner repeated per face
SurfaceMesh unwelded_box() {
  const auto b = box_surface();
  SurfaceMesh s;
  s.vertices.resize(36, 3);
  s.triangles.resize(12, 3);
  for (int f = 0; f < 12; ++f)
    for (int k = 0; k < 3; ++k) {
      s.vertices.row(3 * f + k) = b.vertices.row(b.triangles(f, k));
      s.triangles(f, k) = 3 * f + k;
    }
  return s;
}

TEST(Repair, WeldsDuplicateVerticesIntoAClosedSurface) {
  const auto s = unwelded_box();
  const auto before = analyze_surface(s);
  EXPECT_EQ(before.open_edges, 36);
  EXPECT_EQ(before.duplicate_vertices, 28);
  RepairReport rep;
  const auto fixed = repair_surface(s, {}, &rep);
  EXPECT_EQ(rep.welded_vertices, 28);
  EXPECT_EQ(fixed.vertices.rows(), 8);
  const auto after = analyze_surface(fixed);
  EXPECT_TRUE(after.closed);
  EXPECT_TRUE(after.outward);
  EXPECT_NE(rep.summary().find("28 duplicate vertices welded"), std::string::npos) << rep.summary();
  auto m = tetrahedralize(fixed);
  ASSERT_TRUE(m.ok()) << m.error().message;
}

TEST(Repair, ToleranceWeldsNearDuplicates) {
  auto s = unwelded_box();
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i) s.vertices(i, 0) += 1e-12 * static_cast<double>(i % 3);
  EXPECT_GT(repair_surface(s).vertices.rows(), 8);  // exact welding misses them
  const auto fixed = repair_surface(s, {.weld_tolerance = 1e-9});
  EXPECT_EQ(fixed.vertices.rows(), 8);
  EXPECT_TRUE(analyze_surface(fixed).closed);
}

TEST(Repair, FixesOrientationOfSomeFacesAndOfAWholePart) {
  auto s = box_surface();
  std::swap(s.triangles(5, 1), s.triangles(5, 2));
  std::swap(s.triangles(8, 1), s.triangles(8, 2));
  ASSERT_GT(analyze_surface(s).inconsistent_edges, 0);
  RepairReport rep;
  const auto fixed = repair_surface(s, {}, &rep);
  const auto r = analyze_surface(fixed);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_TRUE(r.outward);
  EXPECT_GE(rep.flipped_triangles, 2);
  EXPECT_EQ(rep.unresolved_orientation, 0);
  // an inside-out part among outward ones is turned around, the others kept
  const auto two = test::merged(box_surface(), test::flipped(box_surface(Vector3d::Constant(2), Vector3d::Constant(3))));
  RepairReport rep2;
  const auto both = repair_surface(two, {}, &rep2);
  EXPECT_EQ(rep2.flipped_triangles, 12);
  EXPECT_NEAR(analyze_surface(both).signed_volume, 2.0, 1e-12);
}

TEST(Repair, RemovesCollapsedAndRepeatedTriangles) {
  auto s = box_surface();
  s.triangles.conservativeResize(14, 3);
  s.triangles.row(12) << 0, 0, 1;           // uses a vertex twice
  s.triangles.row(13) = s.triangles.row(3);  // repeated
  const auto before = analyze_surface(s);
  EXPECT_EQ(before.degenerate_triangles, 1);
  EXPECT_EQ(before.duplicate_triangles, 1);
  RepairReport rep;
  const auto fixed = repair_surface(s, {}, &rep);
  EXPECT_EQ(rep.removed_degenerate, 1);
  EXPECT_EQ(rep.removed_duplicates, 1);
  EXPECT_EQ(fixed.triangles.rows(), 12);
  EXPECT_TRUE(analyze_surface(fixed).outward);
}

TEST(Repair, CleanSurfaceIsUnchanged) {
  const auto s = test::icosphere(2);
  RepairReport rep;
  const auto same = repair_surface(s, {}, &rep);
  EXPECT_FALSE(rep.changed());
  EXPECT_EQ(same.vertices, s.vertices);
  EXPECT_EQ(same.triangles, s.triangles);
  EXPECT_NE(rep.summary().find("nothing to repair"), std::string::npos);
}

}  // namespace
}  // namespace sinew
