// node_green_strain (energy/elastic.hpp) against what the strain of a stretched and of a
// rotated body is: uniaxial stretch by s gives |E|_F = (s^2 - 1) / 2 everywhere; a rigid
// rotation gives none (Green strain, unlike the linear one, does not see rotations).
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "../test_robots.hpp"
#include "energy/elastic.hpp"

namespace sinew {
namespace {
using namespace sinew::testing;

TEST(GreenStrain, UniaxialStretchAndRigidRotation) {
  BoxRobot box = make_box_robot({0.04, 0.02, 0.02}, 4, 2, 2, false);
  auto model = compile_or_die(box.spec, box.mesh);
  ASSERT_TRUE(model);
  const Eigen::VectorXd rest = model->rest_positions();
  EXPECT_LT(node_green_strain(*model, rest).maxCoeff(), 1e-12);

  Eigen::VectorXd stretched = rest;
  const double s = 1.2;
  for (int i = 0; i < model->num_nodes(); ++i) stretched[3 * i] *= s;
  const Eigen::VectorXd e = node_green_strain(*model, stretched);
  EXPECT_NEAR(e.minCoeff(), (s * s - 1) / 2, 1e-12);
  EXPECT_NEAR(e.maxCoeff(), (s * s - 1) / 2, 1e-12);

  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  Eigen::VectorXd rotated = rest;
  for (int i = 0; i < model->num_nodes(); ++i) rotated.segment<3>(3 * i) = R * rest.segment<3>(3 * i);
  EXPECT_LT(node_green_strain(*model, rotated).maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace sinew
