// Feet (model/feet.hpp): contact patches found on generated legs, their projected
// areas against the exact footprint, and the support polygon's margin.
#include <gtest/gtest.h>

#include <cmath>

#include "mesh/mesh_io.hpp"
#include "mesh/primitives.hpp"
#include "model/feet.hpp"

namespace sinew {
namespace {

Eigen::VectorXd flat(const RowMatrixX3d& nodes) {
  Eigen::VectorXd x(3 * nodes.rows());
  for (int i = 0; i < nodes.rows(); ++i) x.segment<3>(3 * i) = nodes.row(i).transpose();
  return x;
}

TEST(Feet, ABoxOnTheGroundHasOneFootOfItsFootprint) {
  const TetMesh box = make_box_tets({0.04, 0.02, 0.03}, 4, 2, 3);
  const RowMatrixX3i surface = boundary_triangles(box);
  const auto feet = find_feet(surface, flat(box.nodes), 1e-6);
  ASSERT_EQ(feet.size(), 1u);
  // the bottom face projects to 0.04 x 0.03 and the side faces to nothing; the bottom ring's
  // nodes carry only a third of the bottom triangles around them, so the area is below it
  EXPECT_NEAR(feet[0].max_xz.x() - feet[0].min_xz.x(), 0.04, 1e-12);
  EXPECT_NEAR(feet[0].max_xz.y() - feet[0].min_xz.y(), 0.03, 1e-12);
  EXPECT_NEAR(feet[0].lowest, 0.0, 1e-12);
  EXPECT_GT(feet[0].area, 0.5 * 0.04 * 0.03);
  EXPECT_LE(feet[0].area, 0.04 * 0.03 + 1e-12);
}

TEST(Feet, ALiftedBoxHasNone) {
  const TetMesh box = make_box_tets({0.04, 0.02, 0.03}, 2, 2, 2, Eigen::Vector3d(0, 0.001, 0));
  EXPECT_TRUE(find_feet(boundary_triangles(box), flat(box.nodes), 1e-4).empty());
}

TEST(Feet, TwoSeparateBlocksAreTwoFeet) {
  const TetMesh a = make_box_tets({0.01, 0.02, 0.01}, 1, 2, 1);
  const TetMesh b = make_box_tets({0.02, 0.01, 0.01}, 2, 1, 1, Eigen::Vector3d(0.05, 0, 0));
  TetMesh m;
  m.nodes.resize(a.nodes.rows() + b.nodes.rows(), 3);
  m.nodes << a.nodes, b.nodes;
  m.tets.resize(a.tets.rows() + b.tets.rows(), 4);
  m.tets << a.tets, (b.tets.array() + static_cast<int>(a.nodes.rows())).matrix();
  const auto feet = find_feet(boundary_triangles(m), flat(m.nodes), 1e-6);
  ASSERT_EQ(feet.size(), 2u);
  EXPECT_GT(feet[0].area, feet[1].area);  // the larger first
  EXPECT_NEAR(feet[0].centroid.x(), 0.06, 1e-12);
  EXPECT_NEAR(feet[1].centroid.x(), 0.005, 1e-12);
}

TEST(SupportPolygon, HullAndMarginOfASquare) {
  std::vector<Eigen::Vector2d> pts{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.2, 0.9}};
  const auto hull = convex_hull_xz(pts);
  EXPECT_EQ(hull.size(), 4u);
  EXPECT_NEAR(support_margin(hull, {0.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(support_margin(hull, {0.9, 0.5}), 0.1, 1e-12);
  EXPECT_NEAR(support_margin(hull, {1.3, 0.5}), -0.3, 1e-12);
  EXPECT_NEAR(support_margin(hull, {2.0, 2.0}), -std::sqrt(2.0), 1e-12);
  // a segment (two feet): everything is outside by its distance
  const auto seg = convex_hull_xz({{0, 0}, {1, 0}});
  EXPECT_NEAR(support_margin(seg, {0.5, 0.2}), -0.2, 1e-12);
}

}  // namespace
}  // namespace sinew
