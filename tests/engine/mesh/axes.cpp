// A file's up axis with its sign and its forward axis (mesh_io.hpp file_rotation): every
// choice is a rotation (outward surfaces stay outward), the chosen axes land on +y and +x,
// the old up-only imports are unchanged, and a forward axis along up is refused.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "mesh/mesh_io.hpp"
#include "test_meshes.hpp"

namespace sinew {
namespace {

using test::box_surface;
using test::TempDir;

TEST(FileAxes, EveryChoiceIsARotationThatPutsUpOnYAndForwardOnX) {
  const UpAxis all[] = {UpAxis::kX, UpAxis::kY, UpAxis::kZ, UpAxis::kNegX, UpAxis::kNegY, UpAxis::kNegZ};
  int pairs = 0;
  for (UpAxis up : all)
    for (UpAxis fw : all) {
      auto R = file_rotation(up, fw);
      if (std::abs(axis_vector(up).dot(axis_vector(fw))) > 0.5) {
        ASSERT_FALSE(R.ok());
        EXPECT_NE(R.error().message.find("square to the up axis"), std::string::npos);
        continue;
      }
      ASSERT_TRUE(R.ok());
      ++pairs;
      EXPECT_NEAR(R->determinant(), 1.0, 1e-15);
      EXPECT_LT((*R * axis_vector(up) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
      EXPECT_LT((*R * axis_vector(fw) - Eigen::Vector3d::UnitX()).norm(), 1e-15);
    }
  EXPECT_EQ(pairs, 24);
}

TEST(FileAxes, WithoutAForwardAxisImportsAreAsBefore) {
  // the mappings imports always used: z up (x, y, z) -> (x, z, -y); x up -> (-y, x, z)
  const Eigen::Vector3d p(1, 2, 3);
  EXPECT_LT((*file_rotation(UpAxis::kY, std::nullopt) * p - p).norm(), 1e-15);
  EXPECT_LT((*file_rotation(UpAxis::kZ, std::nullopt) * p - Eigen::Vector3d(1, 3, -2)).norm(), 1e-15);
  EXPECT_LT((*file_rotation(UpAxis::kX, std::nullopt) * p - Eigen::Vector3d(-2, 1, 3)).norm(), 1e-15);
  EXPECT_LT((*file_rotation(UpAxis::kNegZ, std::nullopt) * p - Eigen::Vector3d(1, -3, 2)).norm(), 1e-15);
}

TEST(FileAxes, AnUpsideDownFileLengthwiseAlongZWalksAlongX) {
  TempDir dir;
  // 5 long in file z, 1 wide in x, 2 tall along file -y (upside down)
  const std::string path = dir.write("b.obj", test::to_obj(box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 5))));
  ImportOptions o;
  o.up_axis = UpAxis::kNegY;
  o.forward_axis = UpAxis::kZ;
  o.on_ground = true;
  auto s = import_surface(path, o);
  ASSERT_TRUE(s.ok()) << s.error().message;
  const auto r = analyze_surface(*s);
  EXPECT_NEAR(r.bbox_max.x() - r.bbox_min.x(), 5.0, 1e-12);  // its length along the walking direction
  EXPECT_NEAR(r.bbox_max.y() - r.bbox_min.y(), 2.0, 1e-12);
  EXPECT_NEAR(r.bbox_max.z() - r.bbox_min.z(), 1.0, 1e-12);
  EXPECT_TRUE(r.outward);
  o.forward_axis = UpAxis::kY;
  auto bad = import_surface(path, o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("square to the up axis (up is -y, forward y)"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace sinew
