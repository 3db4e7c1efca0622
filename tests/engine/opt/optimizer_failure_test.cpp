// The optimizer under failing simulations: trial rollouts that diverge mid-
// optimization are never accepted, the best result so far is kept, and the stop
// reason says what failed.
#include <gtest/gtest.h>

#include <cmath>

#include "../test_robots.hpp"
#include "opt/optimizer.hpp"

namespace sinew {
namespace {

using testing::short_gait;

// the Tripod with a Newton budget of one factorization a step: the gentle start
// simulates, larger contractions diverge (iteration limit), so the line search meets
// failing rollouts
TEST(OptimizerFailures, DivergingTrialsAreRejectedAndTheBestResultIsKept) {
  auto tripod = testing::load_shipped("tripod");
  ASSERT_TRUE(tripod);
  const GaitSettings gait = short_gait();
  auto problem = make_problem(tripod, gait);
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  auto fragile = std::make_shared<Model>(*tripod);
  fragile->max_newton_iterations = 1;
  OptimizationProblem p = *problem;
  p.model = fragile;
  const ControlParameterization param(*fragile, gait.timing, gait.symmetric);

  for (OptimizerMethod method : {OptimizerMethod::kGaussNewton, OptimizerMethod::kLbfgs}) {
    OptimizerOptions opt;
    opt.method = method;
    opt.max_iterations = 6;
    int failed = 0;
    auto res = optimize(p, param, Eigen::VectorXd::Constant(param.num_parameters(), 0.001), opt);
    ASSERT_TRUE(res.ok()) << res.error().message;
    for (size_t i = 0; i < res->iterations.size(); ++i) {
      const IterationReport& r = res->iterations[i];
      failed += r.failed_rollouts;
      ASSERT_TRUE(std::isfinite(r.objective)) << "iteration " << i;
      if (i > 0) {
        EXPECT_LE(r.objective, res->iterations[i - 1].objective) << "iteration " << i;
      }
    }
    // the kept result is a complete, finite simulation with the reported objective
    EXPECT_TRUE(res->trajectory.ok());
    EXPECT_TRUE(std::isfinite(res->objective.total));
    EXPECT_EQ(res->objective.total, res->iterations.back().objective);
    EXPECT_EQ(evaluate_objective(*fragile, res->trajectory, p.targets, gait).total, res->objective.total);
    for (const auto& x : res->trajectory.states) ASSERT_TRUE(x.allFinite());
    EXPECT_TRUE(res->controls.allFinite() && res->controls_post.allFinite());
    EXPECT_GT(failed, 0) << "the scenario should make some trial rollouts diverge; stop reason: " << res->stop_message();
    if (!res->iterations.back().accepted && res->iterations.back().failed_rollouts > 0) {
      EXPECT_NE(res->stop_message().find("trial rollouts did not simulate"), std::string::npos) << res->stop_message();
      EXPECT_NE(res->stop_message().find("keeping the best result"), std::string::npos) << res->stop_message();
    }
    std::printf("%s: %zu iterations, %d diverged trials, objective %.4g -> %.4g, stop: %s\n",
                method == OptimizerMethod::kLbfgs ? "L-BFGS" : "Gauss-Newton", res->iterations.size() - 1, failed,
                res->iterations.front().objective, res->objective.total, res->stop_message().c_str());
  }
}

// a start that does not simulate at all is an error that says so, not a result
TEST(OptimizerFailures, StartThatDivergesIsAnErrorWithTheReason) {
  auto tripod = testing::load_shipped("tripod");
  ASSERT_TRUE(tripod);
  const GaitSettings gait = short_gait();
  auto problem = make_problem(tripod, gait);
  ASSERT_TRUE(problem.ok());
  auto fragile = std::make_shared<Model>(*tripod);
  fragile->max_newton_iterations = 1;
  OptimizationProblem p = *problem;
  p.model = fragile;
  const ControlParameterization param(*fragile, gait.timing, gait.symmetric);
  auto res = optimize(p, param, param.upper_bounds());
  ASSERT_FALSE(res.ok());
  EXPECT_EQ(res.error().code, ErrorCode::kSolver);
  EXPECT_NE(res.error().message.find("do not simulate"), std::string::npos) << res.error().message;
}

}  // namespace
}  // namespace sinew
