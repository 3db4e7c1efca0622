// Gait discovery: deterministic for a seed whatever the number of threads, never worse
// than the default start it is given, its counts add up, and a cancel stops it.
#include "opt/discovery.hpp"

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "opt/optimizer.hpp"

namespace sinew {
namespace {

// a foam block with one cable (4 parameters), on the short gait
struct BoxShortWalk {
  testing::BoxRobot robot = testing::make_box_robot();
  std::shared_ptr<const Model> model = testing::compile_or_die(robot.spec, robot.mesh);
  GaitSettings gait = testing::short_gait();
  Result<OptimizationProblem> problem = make_problem(model, gait);
  ControlParameterization param{*model, gait.timing, gait.symmetric};
};

TEST(Discovery, SameSeedSameResultOnOneOrTwoThreads) {
  const BoxShortWalk s;
  ASSERT_TRUE(s.problem.ok()) << s.problem.error().message;
  const Eigen::VectorXd z0 = Eigen::VectorXd::Constant(s.param.num_parameters(), 0.002);
  DiscoveryOptions opt;
  opt.generations = 2;
  opt.seed = 5;
  opt.threads = 1;
  int progress_calls = 0;
  auto one = discover_gait(*s.problem, s.param, z0, opt, [&](const DiscoveryProgress&) { ++progress_calls; });
  ASSERT_TRUE(one.ok()) << one.error().message;
  opt.threads = 2;
  auto two = discover_gait(*s.problem, s.param, z0, opt);
  ASSERT_TRUE(two.ok()) << two.error().message;
  EXPECT_EQ(one->z, two->z);
  EXPECT_EQ(one->objective, two->objective);
  EXPECT_EQ(one->best_origin, two->best_origin);
  // 13 structured candidates (the default start among them), then 2 generations of 4 + 3 ln(4) = 8
  EXPECT_EQ(one->evaluations, 13 + 2 * 8);
  EXPECT_EQ(one->generations, 2);
  EXPECT_EQ(progress_calls, 3);
  EXPECT_LE(one->objective, one->default_objective) << "the default start is one of the candidates";
  EXPECT_TRUE((one->z.array() >= s.param.lower_bounds().array()).all());
  EXPECT_TRUE((one->z.array() <= s.param.upper_bounds().array()).all());
  // the reported objective is the objective of the reported controls
  Simulator sim(s.model);
  const Trajectory tr = rollout(sim, s.problem->rest_state, s.problem->rest_state, s.param.controls(one->z));
  ASSERT_TRUE(tr.ok());
  EXPECT_NEAR(evaluate_objective(*s.model, tr, s.problem->targets, s.gait).total, one->objective,
              1e-6 * one->objective);
  // another seed searches elsewhere
  opt.seed = 6;
  auto other = discover_gait(*s.problem, s.param, z0, opt);
  ASSERT_TRUE(other.ok());
  EXPECT_NE(other->z, one->z);
}

TEST(Discovery, OptimizerRunsItAndReportsIt) {
  const BoxShortWalk s;
  ASSERT_TRUE(s.problem.ok());
  OptimizerOptions opt = {};
  opt.max_iterations = 1;
  opt.discover = true;
  opt.discovery.generations = 1;
  auto res = optimize(*s.problem, s.param, Eigen::VectorXd::Constant(s.param.num_parameters(), 0.002), opt);
  ASSERT_TRUE(res.ok()) << res.error().message;
  ASSERT_TRUE(res->discovery.has_value());
  EXPECT_GT(res->discovery->evaluations, 13);
  // Gauss-Newton starts from the discovered controls and only improves on them
  EXPECT_NEAR(res->iterations.front().objective, res->discovery->objective, 1e-6 * res->discovery->objective);
  EXPECT_LE(res->objective.total, res->discovery->objective);
}

TEST(Discovery, CancelStopsIt) {
  const BoxShortWalk s;
  ASSERT_TRUE(s.problem.ok());
  std::atomic<bool> cancel{true};
  DiscoveryOptions opt;
  opt.cancel = &cancel;
  auto r = discover_gait(*s.problem, s.param, Eigen::VectorXd::Constant(s.param.num_parameters(), 0.002), opt);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace sinew
