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

// a shipped robot and its settled rest state (model null when either fails: the caller asserts)
struct SettledRobot {
  std::shared_ptr<const Model> model;
  Eigen::VectorXd rest;
};
SettledRobot settled(const std::string& robot) {
  SettledRobot out;
  auto model = testing::load_shipped(robot);
  if (!model) return out;
  Simulator sim(model);
  const SettleResult rest = settle(sim, model->rest_positions());
  if (!succeeded(rest.status)) return out;
  out.model = model;
  out.rest = rest.x;
  return out;
}

void all_simulate(const std::string& robot, int count, unsigned seed) {
  const SettledRobot r = settled(robot);
  ASSERT_TRUE(r.model) << robot << " does not load or settle";
  const auto& model = r.model;
  Simulator sim(model);
  std::mt19937 rng(seed);
  for (int i = 0; i < count; ++i) {
    GaitTiming timing;
    timing.keyframes = i % 2 == 0 ? 4 : 8;
    const ControlParameterization param(*model, timing, false);
    const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();
    Eigen::VectorXd z(param.num_parameters());
    for (int p = 0; p < z.size(); ++p) z[p] = std::uniform_real_distribution<double>(lo[p], hi[p])(rng);
    const Trajectory tr = rollout(sim, r.rest, r.rest, param.controls(z));
    EXPECT_TRUE(tr.ok()) << robot << " trajectory " << i << ": " << testing::describe(tr);
  }
}

TEST(RandomControls, TripodSimulatesEveryInBoundsTrajectory) { all_simulate("tripod", 12, 11); }
TEST(RandomControls, PuppySimulatesEveryInBoundsTrajectory) { all_simulate("puppy", 12, 12); }

// NewtonOptions::factorize_at_convergence (sinew_bench --only reuse measures it) factorizes the
// converged state of every step and hands that factor to the next step as its preconditioner:
// the steps it takes still converge to the same states, within what Newton's tolerance allows
TEST(RandomControls, FactorizingAtConvergenceReachesTheSameStates) {
  const SettledRobot r = settled("tripod");
  ASSERT_TRUE(r.model) << "the Tripod does not load or settle";
  const auto& model = r.model;
  Simulator sim(model);
  GaitTiming timing;
  const ControlParameterization param(*model, timing, false);
  std::mt19937 rng(21);
  const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();
  Eigen::VectorXd z(param.num_parameters());
  for (int p = 0; p < z.size(); ++p) z[p] = std::uniform_real_distribution<double>(lo[p], hi[p])(rng);
  const Eigen::MatrixXd u = param.controls(z).topRows(60);
  sim.reset_warm_start();
  const Trajectory plain = rollout(sim, r.rest, r.rest, u);
  sim.options().factorize_at_convergence = true;
  sim.reset_warm_start();
  const Trajectory extra = rollout(sim, r.rest, r.rest, u);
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

// in-bounds keyframes that the search around the Puppy's turn sampled (asymmetric, the
// turn's timing) and that did not simulate: at step 148 Newton spent 22 damped
// iterations (steps of 1/16 to 1/64) finding the basin, then converged linearly and hit
// the cap of 30 factorizations at residual 5e-3; it converges at 32. Newton now goes
// past the cap (to four times it) while each iteration still lowers the energy
TEST(RandomControls, PuppyTurnSearchCandidateSimulates) {
  const SettledRobot r = settled("puppy");
  ASSERT_TRUE(r.model) << "the Puppy does not load or settle";
  const auto& model = r.model;
  Simulator sim(model);
  GaitTiming timing;  // 24 prep + 2 x 72 steps, 4 keyframes: the turn's
  const ControlParameterization param(*model, timing, false);
  const std::vector<double> z = {0.0014699855858394863, 0.0092913136587129547, 0.029999999999999995, 0.0075533892963530165, 0.028140063957112677, 0.029803171710656318, -0.00045107122702177458, 0.025121516014878175, 0.028787883414345104, 0.029999999999999995, 0.010854380122735794, 0.029999999999999995, 0.029999999999999995, 0.0058084675630785459, 0.0041676073552182119, 0.029999999999999995, 0.029494562967320805, 0.005963923170117705, 0.00075773390911415377, -0.0025195620662690796, -0.0011455778274012569, 0.020966996338338682, 0.029082536692104196, 0.0285158778302349, 0.0021788473140552335, 0.0097003566275477744, 0.010742302116691384, -0.0020025918661757303, 0.00160917802916824, 0.027233370921338821, 0.0095214853170251315, -1.003023034605241e-05};
  ASSERT_EQ(static_cast<int>(z.size()), param.num_parameters());
  const Eigen::VectorXd zv = Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
  sim.reset_warm_start();
  const Trajectory tr = rollout(sim, r.rest, r.rest, param.controls(zv));
  int worst = 0;
  for (const StepReport& r : tr.reports) worst = std::max(worst, r.iterations);
  std::printf("most Newton iterations in a step: %d\n", worst);
  EXPECT_TRUE(tr.ok()) << testing::describe(tr);
}

// two of the robustness bench's "extreme" draws on the Puppy (each keyframe at its lower or
// upper bound with probability 1/4 each, else uniform; `sinew_bench --only robustness
// --trajectories 200 --robot puppy`, seed 102, trajectories 121 and 127) that stopped on the
// iteration limit while Newton was still damped (140 and 91 halvings in 30 and 32
// factorizations, residuals 1.87 and 0.081), because the continuation past the cap asked
// each iteration to cut the residual by a tenth. Past the cap Newton now follows the
// energy: they converge at 48 and 35 factorizations
TEST(RandomControls, PuppyExtremeDrawsStillDampedAtTheCapSimulate) {
  const SettledRobot r = settled("puppy");
  ASSERT_TRUE(r.model) << "the Puppy does not load or settle";
  const auto& model = r.model;
  Simulator sim(model);
  std::mt19937 rng(102);  // the bench's draws, in its order
  for (int i = 0; i <= 127; ++i) {
    GaitTiming timing;
    timing.keyframes = i % 2 == 0 ? 4 : 8;
    const ControlParameterization param(*model, timing, false);
    const Eigen::VectorXd lo = param.lower_bounds(), hi = param.upper_bounds();
    Eigen::VectorXd z(param.num_parameters());
    for (int p = 0; p < z.size(); ++p) {
      z[p] = std::uniform_real_distribution<double>(lo[p], hi[p])(rng);
      const double pick = std::uniform_real_distribution<double>(0, 1)(rng);
      if (pick < 0.25) z[p] = lo[p];
      else if (pick < 0.5) z[p] = hi[p];
    }
    if (i != 121 && i != 127) continue;
    sim.reset_warm_start();
    const Trajectory tr = rollout(sim, r.rest, r.rest, param.controls(z));
    int worst = 0;
    for (const StepReport& rep : tr.reports) worst = std::max(worst, rep.factorizations);
    std::printf("trajectory %d: most factorizations in a step %d (cap %d)\n", i, worst, model->max_newton_iterations);
    EXPECT_TRUE(tr.ok()) << "trajectory " << i << ": " << testing::describe(tr);
    EXPECT_GT(worst, model->max_newton_iterations) << "trajectory " << i << " no longer needs the continuation: it tests nothing";
  }
}

}  // namespace
}  // namespace sinew
