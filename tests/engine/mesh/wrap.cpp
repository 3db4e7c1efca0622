// Repair into a solid (mesh/wrap.cpp): CGAL's alpha wrap of surfaces that cross themselves
// or have holes is one clean closed solid within the distance it states.
#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "mesh/mesh_io.hpp"
#include "mesh/surface_query.hpp"
#include "mesh/wrap.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

// the signed distance to an axis-aligned box (negative inside)
double box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const Eigen::Vector3d q = (p - c).cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

void expect_clean_solid(const SurfaceMesh& s) {
  const SurfaceReport r = analyze_surface(s);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.outward);
  EXPECT_EQ(r.open_edges, 0);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_EQ(r.degenerate_triangles, 0);
  EXPECT_TRUE(r.self_intersections_checked);
  EXPECT_EQ(r.self_intersections, 0);
  EXPECT_EQ(r.components, 1);
}

// two boxes exported as one surface: each crosses the other's faces, TetGen refuses it
TEST(WrapSurface, TwoOverlappingBoxesBecomeOneSolidWithinTheStatedDistance) {
  const Eigen::Vector3d lo_a(0, 0, 0), hi_a(0.1, 0.04, 0.04), lo_b(0.03, -0.02, 0.01), hi_b(0.06, 0.07, 0.03);
  const SurfaceMesh boxes = test::merged(test::box_surface(lo_a, hi_a), test::box_surface(lo_b, hi_b));
  ASSERT_GT(analyze_surface(boxes).self_intersections, 0);
  ASSERT_FALSE(tetrahedralize(boxes).ok());

  WrapReport rep;
  const Result<SurfaceMesh> w = wrap_surface(boxes, WrapOptions{}, &rep);
  ASSERT_TRUE(w.ok()) << w.error().message;
  expect_clean_solid(*w);
  const double diagonal = (Eigen::Vector3d(0.1, 0.07, 0.04) - Eigen::Vector3d(0, -0.02, 0)).norm();
  EXPECT_NEAR(rep.diagonal, diagonal, 1e-12);
  EXPECT_NEAR(rep.alpha, diagonal / 100, 1e-12);
  EXPECT_NEAR(rep.offset, rep.alpha / 6, 1e-12);
  EXPECT_EQ(rep.vertices, w->vertices.rows());
  EXPECT_TRUE(rep.compensated);
  EXPECT_GT(rep.distance, 0);
  EXPECT_LE(rep.distance, rep.bound);
  EXPECT_GT(rep.inside_fraction, 0.05) << "the boxes' faces inside each other are not the outside";

  // measured independently: every point of the wrap is near the union of the boxes ...
  double worst = 0;
  for (Eigen::Index i = 0; i < w->vertices.rows(); ++i) {
    const Eigen::Vector3d p = w->vertices.row(i).transpose();
    worst = std::max(worst, std::abs(std::min(box_distance(p, lo_a, hi_a), box_distance(p, lo_b, hi_b))));
  }
  EXPECT_LE(worst, rep.bound);
  // ... and every corner of the union is near the wrap
  for (const auto* box : {&lo_a, &lo_b}) {
    const Eigen::Vector3d lo = *box, hi = box == &lo_a ? hi_a : hi_b;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
      if (box_distance(p, box == &lo_a ? lo_b : lo_a, box == &lo_a ? hi_b : hi_a) < 0) continue;  // inside the other
      EXPECT_LE(closest_surface_point(w->vertices, w->triangles, p).distance, rep.bound) << "corner " << p.transpose();
    }
  }
  // the same volume as the union (moved back by the offset), and it meshes
  const double union_volume = 0.1 * 0.04 * 0.04 + 0.03 * 0.09 * 0.02 - 0.03 * 0.04 * 0.02;
  EXPECT_NEAR(analyze_surface(*w).signed_volume, union_volume, 0.04 * union_volume);
  const Result<TetMesh> tets = tetrahedralize(*w);
  ASSERT_TRUE(tets.ok()) << tets.error().message;
  EXPECT_EQ(analyze_tets(*tets).inverted_or_flat, 0);
}

// a sphere with a hole (an open surface): closed over, still the sphere
TEST(WrapSurface, AnOpenSurfaceIsClosedOver) {
  SurfaceMesh sphere = test::icosphere(3, 0.05);
  sphere.triangles.conservativeResize(sphere.triangles.rows() - 6, 3);  // a hole
  ASSERT_GT(analyze_surface(sphere).open_edges, 0);
  WrapReport rep;
  const Result<SurfaceMesh> w = wrap_surface(sphere, WrapOptions{}, &rep);
  ASSERT_TRUE(w.ok()) << w.error().message;
  expect_clean_solid(*w);
  EXPECT_LE(rep.distance, rep.bound);
  for (Eigen::Index i = 0; i < w->vertices.rows(); ++i)
    EXPECT_NEAR(w->vertices.row(i).norm(), 0.05, std::max(rep.bound, rep.wrap_to_input)) << "vertex " << i;
  // a solid ball, not a thin shell around both sides of the open surface (the hole is wider
  // than the first alpha: the wrap went in through it until alpha was doubled)
  const double ball = 4.0 / 3.0 * 3.14159265358979 * 0.05 * 0.05 * 0.05;
  EXPECT_NEAR(analyze_surface(*w).signed_volume, ball, 0.1 * ball);
  EXPECT_GT(rep.doubled, 0);
  EXPECT_FALSE(rep.shell);
}

// the animal of overlapping parts (its tail through its rump) wraps into one solid
TEST(WrapSurface, AQuadrupedOfOverlappingPartsWrapsAndMeshes) {
  const SurfaceMesh parts = test::quadruped_parts();
  ASSERT_GT(analyze_surface(parts).self_intersections, 0);
  WrapReport rep;
  const Result<SurfaceMesh> w = wrap_surface(parts, WrapOptions{}, &rep);
  ASSERT_TRUE(w.ok()) << w.error().message;
  expect_clean_solid(*w);
  EXPECT_LE(rep.distance, rep.bound);
  EXPECT_LT(rep.distance, 0.015 * rep.diagonal);
  TetrahedralizeOptions o;
  o.max_nodes = 700;
  const Result<TetMesh> tets = tetrahedralize(*w, o);
  ASSERT_TRUE(tets.ok()) << tets.error().message;
  EXPECT_LE(tets->nodes.rows(), 700);
}

TEST(WrapSurface, RefusesNothingToWrapAndStopsWhenCancelled) {
  const Result<SurfaceMesh> empty = wrap_surface(SurfaceMesh{});
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidInput);
  std::atomic<bool> cancel{true};
  WrapOptions o;
  o.cancel = &cancel;
  const Result<SurfaceMesh> stopped = wrap_surface(test::icosphere(2, 0.05), o);
  ASSERT_FALSE(stopped.ok());
  EXPECT_EQ(stopped.error().code, ErrorCode::kCancelled);
  // a shape error above the accepted one is refused with the distance and what to do
  WrapOptions tight;
  tight.alpha = 0.02;  // coarse for a 10 cm sphere: its facets cut well inside
  tight.max_error = 1e-4;
  const Result<SurfaceMesh> refused = wrap_surface(test::icosphere(3, 0.05), tight);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("smaller alpha"), std::string::npos) << refused.error().message;
}

}  // namespace
}  // namespace sinew
