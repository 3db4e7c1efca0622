#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesh/mesh_io.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

TEST(AnalyzeTets, RegularTet) {
  TetMesh m;
  m.nodes.resize(4, 3);
  m.nodes << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  m.tets.resize(1, 4);
  m.tets << 0, 1, 2, 3;
  if (test::tet_volume(m, 0) < 0) std::swap(m.tets(0, 2), m.tets(0, 3));
  const auto q = analyze_tets(m);
  EXPECT_EQ(q.tets, 1);
  EXPECT_EQ(q.inverted_or_flat, 0);
  const double edge = std::sqrt(8.0);
  EXPECT_NEAR(q.total_volume, edge * edge * edge / (6.0 * std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(q.min_dihedral_deg, std::acos(1.0 / 3.0) * kDeg, 1e-9);
  EXPECT_NEAR(q.max_dihedral_deg, std::acos(1.0 / 3.0) * kDeg, 1e-9);
  EXPECT_NEAR(q.worst_radius_edge_ratio, std::sqrt(6.0) / 4.0, 1e-12);
}

TEST(AnalyzeTets, CornerTet) {
  const auto q = analyze_tets(test::corner_tet());
  EXPECT_NEAR(q.min_volume, 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(q.max_volume, 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(q.min_dihedral_deg, std::acos(1.0 / std::sqrt(3.0)) * kDeg, 1e-9);
  EXPECT_NEAR(q.max_dihedral_deg, 90.0, 1e-9);
  EXPECT_NEAR(q.worst_radius_edge_ratio, std::sqrt(3.0) / 2.0, 1e-12);  // circumradius sqrt(3)/2, shortest edge 1
}

TEST(AnalyzeTets, InvertedAndFlatCounted) {
  TetMesh m;
  m.nodes.resize(5, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0;
  m.tets.resize(3, 4);
  m.tets << 0, 1, 2, 3,  // positive
      0, 2, 1, 3,         // inverted
      0, 1, 4, 2;         // flat
  const auto q = analyze_tets(m);
  EXPECT_EQ(q.tets, 3);
  EXPECT_EQ(q.inverted_or_flat, 2);
  EXPECT_NEAR(q.min_volume, -1.0 / 6.0, 1e-15);
  EXPECT_NEAR(q.total_volume, 0.0, 1e-15);
  EXPECT_TRUE(std::isinf(q.worst_radius_edge_ratio));
  EXPECT_NE(q.summary().find("2 tetrahedra are inverted or flat"), std::string::npos) << q.summary();
}

TEST(AnalyzeTets, TetGenMeshOfASphereHasBoundedQuality) {
  auto m = tetrahedralize(test::icosphere(2), {.max_radius_edge_ratio = 1.414, .max_volume = 0.005});
  ASSERT_TRUE(m.ok()) << m.error().message;
  const auto q = analyze_tets(*m);
  EXPECT_EQ(q.inverted_or_flat, 0);
  EXPECT_GT(q.min_dihedral_deg, 0.0);
  EXPECT_LT(q.max_dihedral_deg, 180.0);
  EXPECT_GT(q.min_volume, 0.0);
  EXPECT_NE(q.summary().find(std::to_string(q.tets) + " tetrahedra"), std::string::npos);
}

TEST(AnalyzeTets, EmptyMesh) {
  const auto q = analyze_tets(TetMesh{});
  EXPECT_EQ(q.tets, 0);
  EXPECT_EQ(q.total_volume, 0.0);
  EXPECT_NE(q.summary().find("no tetrahedra"), std::string::npos);
}

}  // namespace
}  // namespace sinew
