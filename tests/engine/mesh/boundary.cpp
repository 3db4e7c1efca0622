#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "mesh/mesh_io.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

Eigen::Vector3d normal_of(const TetMesh& m, const RowMatrixX3i& b, Eigen::Index f) {
  const Eigen::Vector3d a = m.nodes.row(b(f, 0)), p = m.nodes.row(b(f, 1)), c = m.nodes.row(b(f, 2));
  return (p - a).cross(c - a);
}

TEST(BoundaryTriangles, SingleTetFacesAreOutwardSortedAndRotated) {
  const auto m = test::corner_tet();
  const auto b = boundary_triangles(m);
  ASSERT_EQ(b.rows(), 4);
  RowMatrixX3i expected(4, 3);
  expected << 0, 2, 1,  // z = 0 face, normal -z
      0, 1, 3,          // y = 0 face, normal -y
      0, 3, 2,          // x = 0 face, normal -x
      1, 2, 3;          // slanted face, normal (1,1,1)
  EXPECT_EQ(b, expected);
  const Eigen::Vector3d centroid = m.nodes.colwise().mean();
  for (Eigen::Index f = 0; f < 4; ++f) {
    const Eigen::Vector3d x = m.nodes.row(b(f, 0));
    EXPECT_GT(normal_of(m, b, f).dot(x - centroid), 0.0) << "face " << f;
  }
}

TEST(BoundaryTriangles, InvertedTetStillGivesOutwardFaces) {
  auto m = test::corner_tet();
  m.tets << 0, 2, 1, 3;  // negative orientation
  const auto b = boundary_triangles(m);
  ASSERT_EQ(b.rows(), 4);
  EXPECT_EQ(b, boundary_triangles(test::corner_tet()));
}

TEST(BoundaryTriangles, SharedFaceIsInterior) {
  TetMesh m;
  m.nodes.resize(5, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  m.tets.resize(2, 4);
  m.tets << 0, 1, 2, 3, 1, 2, 3, 4;
  if (test::tet_volume(m, 1) < 0) std::swap(m.tets(1, 2), m.tets(1, 3));
  const auto b = boundary_triangles(m);
  ASSERT_EQ(b.rows(), 6);
  for (Eigen::Index f = 0; f < b.rows(); ++f) {
    std::array<int, 3> key{b(f, 0), b(f, 1), b(f, 2)};
    std::sort(key.begin(), key.end());
    EXPECT_NE(key, (std::array<int, 3>{1, 2, 3}));
  }
  const SurfaceMesh s{m.nodes, b};
  const auto r = analyze_surface(s);
  EXPECT_TRUE(r.outward);
  EXPECT_NEAR(r.signed_volume, test::tet_volume(m, 0) + test::tet_volume(m, 1), 1e-12);
}

TEST(BoundaryTriangles, TetrahedralizedCubeIsOutwardWithAreaSix) {
  auto m = tetrahedralize(test::box_surface(), {.max_volume = 0.01});
  ASSERT_TRUE(m.ok()) << m.error().message;
  const auto b = boundary_triangles(*m);
  ASSERT_GT(b.rows(), 12);
  double area = 0;
  std::array<int, 3> previous{-1, -1, -1};
  for (Eigen::Index f = 0; f < b.rows(); ++f) {
    const Eigen::Vector3d n = normal_of(*m, b, f);
    area += 0.5 * n.norm();
    // on a unit cube the outward normal is the axis of the face the triangle lies on
    const Eigen::Vector3d centre = (m->nodes.row(b(f, 0)) + m->nodes.row(b(f, 1)) + m->nodes.row(b(f, 2))) / 3.0;
    const Eigen::Vector3d out = n.normalized();
    EXPECT_GT(out.dot(centre - Eigen::Vector3d::Constant(0.5)), 0.0) << "face " << f;
    EXPECT_NEAR(out.cwiseAbs().maxCoeff(), 1.0, 1e-9) << "face " << f;
    // deterministic order: sorted by the sorted triple, smallest index first, no duplicates
    std::array<int, 3> key{b(f, 0), b(f, 1), b(f, 2)};
    EXPECT_EQ(*std::min_element(key.begin(), key.end()), key[0]);
    std::sort(key.begin(), key.end());
    EXPECT_LT(previous, key);
    previous = key;
  }
  EXPECT_NEAR(area, 6.0, 1e-9);
  const auto r = analyze_surface(SurfaceMesh{m->nodes, b});
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.outward);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_NEAR(r.signed_volume, 1.0, 1e-9);
}

TEST(BoundaryTriangles, EmptyMesh) { EXPECT_EQ(boundary_triangles(TetMesh{}).rows(), 0); }

}  // namespace
}  // namespace sinew
