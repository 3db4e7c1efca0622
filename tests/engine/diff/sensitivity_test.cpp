// Trajectory sensitivities dx/dz against central finite differences of whole rollouts.
#include "diff/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "diff/finite_difference.hpp"
#include "diff/trajectory_check.hpp"

namespace sinew {
namespace {

// worst relative error over the checked parameters of dx/dz and dCOM/dz (whole
// trajectories stacked) against fourth-order central differences
double check_sensitivities(const std::shared_ptr<const Model>& model, const GaitTiming& timing, bool symmetric,
                           unsigned seed, int threads, int max_params = 1000, double eps = 1e-6,
                           double newton_tolerance = TrajectoryCheckOptions{}.newton_tolerance) {
  TrajectoryCheckOptions o;
  o.newton_tolerance = newton_tolerance;
  o.timing = timing;
  o.symmetric = symmetric;
  o.seed = seed;
  o.threads = threads;
  o.max_parameters = max_params;
  o.eps = eps;  // small enough that contact-switch nonlinearity does not dominate, above Newton noise
  auto checks = check_trajectory_sensitivities(model, o);
  EXPECT_TRUE(checks.ok()) << (checks ? "" : checks.error().message);
  if (!checks) return 1.0;
  double worst = 0;
  for (const auto& c : *checks) worst = std::max({worst, c.state_error, c.com_error});
  EXPECT_FALSE(checks->empty());
  return worst;
}

TEST(Sensitivity, BoxRobotMatchesFiniteDifferences) {
  auto robot = testing::make_box_robot();
  robot.spec.ground.friction = 100;
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  GaitTiming timing{6, 12, 4};
  const double err = check_sensitivities(model, timing, false, 3, 1, 1000, 3e-7);
  EXPECT_LT(err, 1e-5);
}

// whole rollouts of the shipped robots (a shortened gait: 4 prep + 2 x 12 cycle steps; every
// fourth parameter, to keep the suite fast: `check-derivatives` does all of them)
TEST(Sensitivity, TripodMatchesFiniteDifferences) {
  EXPECT_LT(check_sensitivities(testing::load_shipped("tripod"), GaitTiming{4, 12, 4}, false, 5, 2, 4), 1e-5);
}

TEST(Sensitivity, SymmetricPuppyMatchesFiniteDifferences) {
  EXPECT_LT(check_sensitivities(testing::load_shipped("puppy"), GaitTiming{4, 12, 4}, true, 7, 2, 4), 1e-5);
}

// the Coulomb law loads each step's friction with the step's own solution, so a step's Jacobian
// is its Hessian plus the load's columns (sim/step_jacobian.hpp). At slip speeds of 1e-4 and
// 1e-3 m/s: at the default 1e-5 the stick zone is 0.33 um wide a step and central differences
// of a micrometre cross it (3.5e-3 there, measured 2026-12-22; the derivative is the same code)
void coulomb(RobotSpec& s, double slip) {
  s.ground.friction_model = FrictionModel::kCoulomb;
  s.ground.coulomb_friction = 0.6;
  s.ground.coulomb_slip_speed = slip;
}
TEST(Sensitivity, CoulombTripodMatchesFiniteDifferences) {
  for (double slip : {1e-4, 1e-3}) {
    auto model = testing::load_shipped("tripod", [&](RobotSpec& s) { coulomb(s, slip); });
    ASSERT_TRUE(model && model->coulomb);
    EXPECT_LT(check_sensitivities(model, GaitTiming{4, 12, 4}, false, 5, 2, 2, slip < 1e-3 ? 2e-7 : 1e-6, 1e-10), 1e-5)
        << "slip speed " << slip;
  }
}

// tension control (paper appendix A): the controls are cable tensions
TEST(Sensitivity, TensionControlMatchesFiniteDifferences) {
  TrajectoryCheckOptions o;
  o.mode = ControlMode::kTension;
  o.eps = 1e-5;  // [N]
  o.max_parameters = 4;
  auto checks = check_trajectory_sensitivities(testing::load_shipped("tripod"), o);
  ASSERT_TRUE(checks.ok()) << checks.error().message;
  for (const auto& c : *checks) {
    EXPECT_LT(c.state_error, 1e-5) << "parameter " << c.parameter;
    EXPECT_LT(c.com_error, 1e-5) << "parameter " << c.parameter;
  }
}

TEST(Sensitivity, TwoWorkersGiveTheSameAnswer) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  Simulator sim(model);
  const SettleResult rest = settle(sim, model->rest_positions());
  const ControlParameterization param(*model, GaitTiming{4, 8, 4}, false);
  Eigen::VectorXd z = Eigen::VectorXd::Constant(param.num_parameters(), 0.004);
  const Trajectory tr = rollout(sim, rest.x, rest.x, param.controls(z));
  SensitivityOptions one, two;
  one.threads = 1;
  two.threads = 2;
  auto a = trajectory_sensitivities(model, tr, param, one);
  auto b = trajectory_sensitivities(model, tr, param, two);
  ASSERT_TRUE(a.ok() && b.ok());
  // the workers precondition with different earlier factorizations, so the answers
  // agree to the solver tolerance, not bit for bit
  for (int k = 0; k < param.steps(); ++k) {
    EXPECT_LE((a->com[k] - b->com[k]).norm(), 1e-9 * (a->com[k].norm() + 1e-12));
    EXPECT_LE((a->gamma[k] - b->gamma[k]).norm(), 1e-9 * (a->gamma[k].norm() + 1e-12));
  }
}

TEST(Sensitivity, IncompleteTrajectoryIsAnError) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  const ControlParameterization param(*model, GaitTiming{4, 8, 4}, false);
  Trajectory tr;
  tr.failed_step = 3;
  auto j = trajectory_sensitivities(model, tr, param);
  EXPECT_FALSE(j.ok());
}

}  // namespace
}  // namespace sinew
