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

}  // namespace
}  // namespace sinew
