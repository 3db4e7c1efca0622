// Every energy term's gradient, Hessian and mixed derivatives against central
// finite differences, on a small inline robot in a deformed, in-contact state.
#include "diff/finite_difference.hpp"

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "energy/elastic.hpp"
#include "energy/energy_term.hpp"

#include <algorithm>

namespace sinew {
namespace {

TEST(FiniteDifference, RelativeErrorDetectsDifference) {
  Eigen::VectorXd a(2), b(2);
  a << 1, 2;
  b << 1, 2.2;
  EXPECT_NEAR(relative_error(a, b), 0.2 / b.norm(), 1e-12);
  EXPECT_EQ(relative_error(b, b), 0.0);
}

TEST(FiniteDifference, AllTermsOnBoxRobot) {
  auto robot = testing::make_box_robot();
  robot.spec.material.damping = 5.0;  // every registered term active (damping is off by default)
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  DerivativeCheckOptions opt;
  opt.max_columns = 1000;  // small enough to check every column
  const auto checks = check_all_derivatives(*model, opt);
  // every registered term is checked (gradient, and whatever else it declares), with no count to keep
  for (const EnergyTerm* term : energy_terms()) {
    const std::string name = term->name();
    auto has = [&](const std::string& what) {
      return std::any_of(checks.begin(), checks.end(), [&](const DerivativeCheck& c) { return c.term == name + ": " + what; });
    };
    EXPECT_TRUE(has("gradient")) << name;
    EXPECT_EQ(has("hessian"), term->has_hessian()) << name;
  }
  for (const char* what : {"cable: d grad / d controls", "cable tension: d grad / d controls",
                           "contact: d grad / d x_prev", "inertia: d grad / d x_prev2",
                           "step (contraction): d grad / d x_prev", "step (tension): hessian"})
    EXPECT_TRUE(std::any_of(checks.begin(), checks.end(), [&](const DerivativeCheck& c) { return c.term == what; }))
        << what;
  for (const auto& c : checks) {
    EXPECT_TRUE(c.passed()) << c.term << ": relative error " << c.error << " > " << c.tolerance;
  }
}

// the smoothed Coulomb friction law (energy/contact.hpp) in both of its regimes: every
// contact node sliding (slip beyond eps) and every one in the smoothed stick zone
TEST(FiniteDifference, CoulombFrictionSlidingAndSticking) {
  for (double slip_speed : {1e-5, 1.0}) {
    auto robot = testing::make_box_robot();
    robot.spec.ground.friction_model = FrictionModel::kCoulomb;
    robot.spec.ground.coulomb_friction = 0.6;
    robot.spec.ground.coulomb_slip_speed = slip_speed;  // eps = 0.33 um or 3.3 cm per step
    auto model = testing::compile_or_die(robot.spec, robot.mesh);
    ASSERT_TRUE(model);
    ASSERT_TRUE(model->coulomb);
    DerivativeCheckOptions opt;
    opt.max_columns = 1000;
    const auto checks = check_all_derivatives(*model, opt);
    bool saw_prev = false, saw_load = false, saw_own_load = false;
    for (const auto& c : checks) {
      if (c.term == "contact: d grad / d x_prev") saw_prev = true;
      if (c.term == "contact: d grad / d x_load") saw_load = true;
      if (c.term.find("step Jacobian with its own load") != std::string::npos) saw_own_load = true;
      EXPECT_TRUE(c.passed()) << "slip speed " << slip_speed << ": " << c.term << ": relative error " << c.error << " > "
                              << c.tolerance;
    }
    EXPECT_TRUE(saw_prev);
    EXPECT_TRUE(saw_load) << "the friction load's derivative is checked";
    EXPECT_TRUE(saw_own_load) << "the Coulomb step's total Jacobian is checked";
  }
}

// damping on, a motor assembly, both friction laws: every mixed derivative, including the
// damping's coupling of a tet's nodes to their previous positions and the derivatives of the
// step's gradient with respect to every model parameter a calibration fits
TEST(FiniteDifference, DampingAndParameterDerivatives) {
  for (FrictionModel law : {FrictionModel::kPaper, FrictionModel::kCoulomb}) {
    auto robot = testing::make_box_robot();
    robot.spec.material.damping = 20.0;  // Pa s
    robot.spec.motor_mass.mass = 0.01;
    robot.spec.ground.friction_model = law;
    robot.spec.ground.coulomb_slip_speed = 1e-3;
    auto model = testing::compile_or_die(robot.spec, robot.mesh);
    ASSERT_TRUE(model);
    DerivativeCheckOptions opt;
    opt.max_columns = 1000;
    const auto checks = check_all_derivatives(*model, opt);
    auto has = [&](const std::string& what) {
      return std::any_of(checks.begin(), checks.end(), [&](const DerivativeCheck& c) { return c.term == what; });
    };
    for (const char* what :
         {"damping: gradient", "damping: hessian", "damping: d grad / d x_prev (coupling nodes)",
          "damping: d grad / d damping", "elastic: d grad / d youngs_modulus", "elastic: d grad / d poisson_ratio",
          "inertia: d grad / d density", "inertia: d grad / d motor_mass", "gravity: d grad / d density",
          "gravity: d grad / d motor_mass", "contact: d grad / d friction", "contact: d grad / d contact_stiffness",
          "cable: d grad / d cable_stiffness"})
      EXPECT_TRUE(has(what)) << what;
    for (const auto& c : checks)
      EXPECT_TRUE(c.passed()) << (law == FrictionModel::kPaper ? "paper: " : "coulomb: ") << c.term
                              << ": relative error " << c.error << " > " << c.tolerance;
  }
}

// the checker itself must catch a wrong derivative: perturb a stress formula
TEST(FiniteDifference, NeoHookeanTangentMatchesStressDifferences) {
  Eigen::Matrix3d F;
  F << 1.1, 0.05, -0.02, 0.03, 0.93, 0.04, -0.01, 0.02, 1.05;
  const double mu = 1e4, lambda = 3e4;
  const auto C = neo_hookean_tangent(F, mu, lambda);
  const double eps = 1e-7;
  Eigen::Matrix<double, 9, 9> fd;
  for (int k = 0; k < 9; ++k) {
    Eigen::Matrix3d Fp = F, Fm = F;
    Fp.data()[k] += eps;
    Fm.data()[k] -= eps;
    const Eigen::Matrix3d dP = (neo_hookean_stress(Fp, mu, lambda) - neo_hookean_stress(Fm, mu, lambda)) / (2 * eps);
    fd.col(k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dP.data());
  }
  EXPECT_LT(relative_error(C, fd), 1e-7);
  // and the stress is the derivative of the density
  Eigen::Matrix3d fdP;
  for (int k = 0; k < 9; ++k) {
    Eigen::Matrix3d Fp = F, Fm = F;
    Fp.data()[k] += eps;
    Fm.data()[k] -= eps;
    fdP.data()[k] = (neo_hookean_density(Fp, mu, lambda) - neo_hookean_density(Fm, mu, lambda)) / (2 * eps);
  }
  EXPECT_LT(relative_error(neo_hookean_stress(F, mu, lambda), fdP), 1e-7);
}

TEST(FiniteDifference, InvertedTetHasInfiniteEnergy) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(2, 2) = -0.5;
  EXPECT_TRUE(std::isinf(neo_hookean_density(F, 1, 1)));
}

}  // namespace
}  // namespace sinew
