// The zoo (mesh/zoo.hpp): every generated design is one clean closed solid, outward and
// without crossings (so meshing needs no repair), about as long as it was built, standing
// on the ground plane's side it was built on (y up); the pieces are signed distances.
#include <gtest/gtest.h>

#include <set>

#include "mesh/mesh_io.hpp"
#include "mesh/wrap.hpp"
#include "mesh/zoo.hpp"

namespace sinew {
namespace {

TEST(Zoo, PiecesAreSignedDistances) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0);
  EXPECT_NEAR(capsule_distance(Eigen::Vector3d(0.5, 0.3, 0), a, b, 0.1), 0.2, 1e-12);
  EXPECT_NEAR(capsule_distance(Eigen::Vector3d(-0.3, 0, 0), a, b, 0.1), 0.2, 1e-12);
  EXPECT_LT(capsule_distance(Eigen::Vector3d(0.5, 0.05, 0), a, b, 0.1), 0);
  const Eigen::Vector3d c(0, 0, 0), h(1, 0.5, 0.25);
  EXPECT_NEAR(rounded_box_distance(Eigen::Vector3d(2, 0, 0), c, h, 0.1), 1.0, 1e-12);
  EXPECT_NEAR(rounded_box_distance(Eigen::Vector3d(0, 0, 0), c, h, 0.1), -0.25, 1e-12);
  EXPECT_NEAR(ellipsoid_distance(Eigen::Vector3d(0, 2, 0), c, Eigen::Vector3d(1, 1, 1)), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(smooth_min(0.0, 1.0, 0.1), 0.0);  // apart by more than the blend: the minimum
  EXPECT_LT(smooth_min(0.0, 0.0, 0.1), 0.0);         // within it: below both (the blend fills the joint)
}

TEST(Zoo, EveryDesignIsACleanClosedSolid) {
  const std::vector<ZooDesign> zoo = zoo_designs();
  ASSERT_GE(zoo.size(), 8u);
  std::set<std::string> names;
  for (const ZooDesign& z : zoo) {
    SCOPED_TRACE(z.name);
    EXPECT_TRUE(names.insert(z.name).second) << "two designs named " << z.name;
    EXPECT_EQ(find_zoo_design(zoo, z.name), &z);
    const SurfaceMesh s = zoo_surface(z, 0.025);
    const SurfaceReport r = analyze_surface(s);
    EXPECT_TRUE(r.closed);
    EXPECT_TRUE(r.outward);
    EXPECT_EQ(r.components, 1);
    EXPECT_EQ(r.degenerate_triangles, 0);
    EXPECT_EQ(r.inconsistent_edges, 0);
    EXPECT_TRUE(r.self_intersections_checked);
    EXPECT_EQ(r.self_intersections, 0);
    EXPECT_TRUE(needs_wrap(r).empty()) << needs_wrap(r);
    // inside the box it was built in, and filling most of it along x (nothing cut off)
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(r.bbox_min[k], z.lo[k]);
      EXPECT_LE(r.bbox_max[k], z.hi[k]);
    }
    EXPECT_GT(r.bbox_max.x() - r.bbox_min.x(), 0.7 * (z.hi.x() - z.lo.x()));
    EXPECT_NEAR(r.bbox_min.y(), 0.012, 1e-9);  // built standing on y = 0, its soles cut flat a little above it
  }
  EXPECT_EQ(find_zoo_design(zoo, "no such design"), nullptr);
}

}  // namespace
}  // namespace sinew
