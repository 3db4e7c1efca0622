// Every control trajectory within the motors' bounds simulates: random smooth ones
// (the gait parameterization with every keyframe uniform in its bounds, symmetry
// off) on the shipped robots, from the settled rest state. `sinew_bench --only
// robustness` runs a thousand per robot; this runs a dozen on each.
#include <gtest/gtest.h>

#include <random>

#include "../test_robots.hpp"
#include "control/parameterization.hpp"

namespace sinew {
namespace {

void all_simulate(const std::string& robot, int count, unsigned seed) {
  auto model = testing::load_shipped(robot);
  ASSERT_TRUE(model);
  Simulator sim(model);
  const SettleResult rest = settle(sim, model->rest_positions());
  ASSERT_TRUE(succeeded(rest.status));
  std::mt19937 rng(seed);
  for (int i = 0; i < count; ++i) {
    GaitTiming timing;
    timing.keyframes = i % 2 == 0 ? 4 : 8;
    const ControlParameterization param(*model, timing, false);
    const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();
    Eigen::VectorXd z(param.num_parameters());
    for (int p = 0; p < z.size(); ++p) z[p] = std::uniform_real_distribution<double>(lo[p], hi[p])(rng);
    const Trajectory tr = rollout(sim, rest.x, rest.x, param.controls(z));
    EXPECT_TRUE(tr.ok()) << robot << " trajectory " << i << ": " << testing::describe(tr);
  }
}

TEST(RandomControls, TripodSimulatesEveryInBoundsTrajectory) { all_simulate("tripod", 12, 11); }
TEST(RandomControls, PuppySimulatesEveryInBoundsTrajectory) { all_simulate("puppy", 12, 12); }

// NewtonOptions::factorize_at_convergence (sinew_bench --only reuse measures it) factorizes the
// converged state of every step and hands that factor to the next step as its preconditioner:
// the steps it takes still converge to the same states, within what Newton's tolerance allows
TEST(RandomControls, FactorizingAtConvergenceReachesTheSameStates) {
  auto model = testing::load_shipped("tripod");
  ASSERT_TRUE(model);
  Simulator sim(model);
  const SettleResult rest = settle(sim, model->rest_positions());
  ASSERT_TRUE(succeeded(rest.status));
  GaitTiming timing;
  const ControlParameterization param(*model, timing, false);
  std::mt19937 rng(21);
  const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();
  Eigen::VectorXd z(param.num_parameters());
  for (int p = 0; p < z.size(); ++p) z[p] = std::uniform_real_distribution<double>(lo[p], hi[p])(rng);
  const Eigen::MatrixXd u = param.controls(z).topRows(60);
  sim.reset_warm_start();
  const Trajectory plain = rollout(sim, rest.x, rest.x, u);
  sim.options().factorize_at_convergence = true;
  sim.reset_warm_start();
  const Trajectory extra = rollout(sim, rest.x, rest.x, u);
  ASSERT_TRUE(plain.ok()) << testing::describe(plain);
  ASSERT_TRUE(extra.ok()) << testing::describe(extra);
  double worst = 0;
  for (int k = 1; k <= plain.steps(); ++k) {
    EXPECT_FALSE(plain.reports[k - 1].converged_factorization);
    EXPECT_TRUE(extra.reports[k - 1].converged_factorization) << "step " << k;
    worst = std::max(worst, (plain.states[k] - extra.states[k]).cwiseAbs().maxCoeff());
  }
  std::printf("largest node coordinate difference over %d steps: %.3g m\n", plain.steps(), worst);
  EXPECT_LT(worst, 1e-5 * model->body_length);  // 1.4 um on the Tripod; measured 0.03 um
}

}  // namespace
}  // namespace sinew
