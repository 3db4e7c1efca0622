// The body's heading (model.hpp heading_angle): exact on rigid rotations of the rest shape,
// independent of translation, and its gradient against central finite differences on a
// deformed state (the heading objective term and its sensitivities rest on both).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

#include <Eigen/Geometry>

#include "../test_robots.hpp"
#include "model/model.hpp"

namespace sinew {
namespace {

Eigen::VectorXd rotated(const Model& m, double angle_about_y, const Eigen::Vector3d& shift) {
  const Eigen::VectorXd X = m.rest_positions();
  const Eigen::Vector3d c = center_of_mass(m, X);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle_about_y, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::VectorXd x(X.size());
  for (int i = 0; i < m.num_nodes(); ++i) x.segment<3>(3 * i) = R * (X.segment<3>(3 * i) - c) + c + shift;
  return x;
}

TEST(Heading, RigidRotationsGiveTheirAngleLeftPositive) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  const Model& m = *model;
  EXPECT_NEAR(heading_angle(m, m.rest_positions()), 0, 1e-14);
  for (double deg : {-170.0, -90.0, -12.5, 3.0, 45.0, 135.0}) {
    // a rotation by -a about +y turns +x towards +z: a left turn by a
    const double a = deg * M_PI / 180;
    EXPECT_NEAR(heading_angle(m, rotated(m, -a, Eigen::Vector3d(0.3, -0.01, 2.0))), a, 1e-12) << deg << " deg";
  }
}

TEST(Heading, GradientMatchesFiniteDifferences) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  const Model& m = *model;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.002);
  Eigen::VectorXd x = rotated(m, 0.4, Eigen::Vector3d(0.01, 0, -0.02));
  for (int i = 0; i < x.size(); ++i) x[i] += noise(rng);  // not a rigid motion
  const Eigen::VectorXd g = heading_angle_gradient(m, x);
  Eigen::VectorXd fd(x.size());
  const double h = 1e-7;
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    fd[i] = (heading_angle(m, xp) - heading_angle(m, xm)) / (2 * h);
  }
  EXPECT_LT((g - fd).norm(), 1e-6 * fd.norm()) << "analytic " << g.head(6).transpose() << "\nfd " << fd.head(6).transpose();
  // a translation does not change the heading: the gradient sums to zero per axis
  for (int a = 0; a < 3; ++a) {
    double sum = 0;
    for (int i = 0; i < m.num_nodes(); ++i) sum += g[3 * i + a];
    EXPECT_NEAR(sum, 0, 1e-9 * g.norm());
  }
}

// the up axis (up_vector): +y at rest, R e_y under any rigid rotation R (whatever the axis) and
// translation, vertical under a squash along y; it is linear in x with du/dx_i = a_i I, against
// central differences on a deformed state; tilt_deg and the up axis agree on rigid motions
TEST(UpVector, RigidRotationsCarryItAndASquashKeepsItVertical) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  const Model& m = *model;
  const Eigen::VectorXd X = m.rest_positions();
  EXPECT_LT((up_vector(m, X) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  const Eigen::Vector3d c = center_of_mass(m, X);
  for (const auto& [deg, axis] : {std::pair{20.0, Eigen::Vector3d(1, 0, 0)}, std::pair{75.0, Eigen::Vector3d(0.3, 0.2, 1)},
                                  std::pair{160.0, Eigen::Vector3d(1, 1, 1)}}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()).toRotationMatrix();
    Eigen::VectorXd x(X.size());
    for (int i = 0; i < m.num_nodes(); ++i) x.segment<3>(3 * i) = R * (X.segment<3>(3 * i) - c) + c + Eigen::Vector3d(0.2, 0.1, -1);
    EXPECT_LT((up_vector(m, x) - R.col(1)).norm(), 1e-12) << deg << " deg";
    EXPECT_NEAR(std::acos(up_vector(m, x).normalized().y()) * 180 / M_PI, tilt_deg(m, x), 1e-8) << deg << " deg";
  }
  Eigen::VectorXd squashed = X;
  for (int i = 0; i < m.num_nodes(); ++i) squashed[3 * i + 1] = 0.6 * X[3 * i + 1];
  const Eigen::Vector3d u = up_vector(m, squashed);
  EXPECT_NEAR(u.y(), 0.6, 1e-12);
  EXPECT_LT(std::hypot(u.x(), u.z()), 1e-12);
}

TEST(UpVector, ItsWeightsAreItsGradient) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  const Model& m = *model;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.002);
  Eigen::VectorXd x = rotated(m, 0.7, Eigen::Vector3d(0.01, 0, -0.02));
  for (int i = 0; i < x.size(); ++i) x[i] += noise(rng);
  const Eigen::VectorXd a = up_vector_weights(m);
  EXPECT_NEAR(a.sum(), 0, 1e-12 * a.cwiseAbs().sum()) << "a translation does not move it";
  const double h = 1e-6;
  double worst = 0;
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    const Eigen::Vector3d fd = (up_vector(m, xp) - up_vector(m, xm)) / (2 * h);
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    expected[i % 3] = a[i / 3];
    worst = std::max(worst, (fd - expected).norm());
  }
  EXPECT_LT(worst, 1e-7 * a.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace sinew
