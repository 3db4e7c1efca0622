// The objective's gradient (through the trajectory sensitivities) against finite
// differences, and the optimizer's contract: never a worse accepted step, bounds
// respected, cancellation honoured, progress reported.
#include "opt/optimizer.hpp"

#include <algorithm>
#include <atomic>
#include <functional>
#include <random>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "diff/finite_difference.hpp"

namespace sinew {
namespace {

using testing::short_gait;

// the Tripod on the short gait, settled, with its parameterization
struct TripodSetup {
  TripodSetup() = default;
  explicit TripodSetup(const std::function<void(RobotSpec&)>& edit) : model(testing::load_shipped("tripod", edit)) {}
  std::shared_ptr<const Model> model = testing::load_shipped("tripod");
  GaitSettings gait = short_gait();
  Result<OptimizationProblem> problem = make_problem(model, gait);
  ControlParameterization param{*model, gait.timing, gait.symmetric};
};

// every reported iteration keeps or lowers the objective, the result beats the start, z stays in bounds
void expect_descent_within_bounds(const OptimizationResult& res, const ControlParameterization& param) {
  for (size_t i = 1; i < res.iterations.size(); ++i) EXPECT_LE(res.iterations[i].objective, res.iterations[i - 1].objective);
  EXPECT_LT(res.objective.total, res.iterations[0].objective);
  EXPECT_TRUE((res.z.array() >= param.lower_bounds().array()).all());
  EXPECT_TRUE((res.z.array() <= param.upper_bounds().array()).all());
}

// the objective's gradient (forward sensitivities and adjoint) against finite differences of
// rollouts, with the COM height free (the default) or weighted too, and the heading term on
// a turning target, with the COM offset fixed (the paper's) or free
// (upright_only: the upright term alone, with its bound at 0 degrees so every step counts)
void check_objective_gradient(double com_height_weight, double heading_weight = 0, bool offset_free = false,
                              bool upright_only = false) {
  const TripodSetup t;
  ASSERT_TRUE(t.problem.ok());
  [[maybe_unused]] const auto& model = t.model;
  GaitSettings g = t.gait;
  g.com_height_weight = com_height_weight;
  g.heading_weight = heading_weight;
  g.com_offset_free = offset_free;
  if (upright_only) {
    g.com_weight = g.com_height_weight = g.heading_weight = g.slack_weight = 0;
    g.max_tilt_deg = 0;
    g.tilt_weight = 1;
  }
  Result<OptimizationProblem> problem = t.problem;
  if (heading_weight > 0) {  // a tight left arc, so the target heading changes along the horizon
    g.target.kind = TargetPath::Kind::kArc;
    g.target.radius = 0.05;
    g.target.turn_left = true;
    problem = make_problem(model, g);
    ASSERT_TRUE(problem.ok());
  }
  const ControlParameterization& param = t.param;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pick(0.0, 0.01);
  Eigen::VectorXd z(param.num_parameters());
  for (int p = 0; p < z.size(); ++p) z[p] = pick(rng);
  Simulator sim(model);
  sim.options().tolerance = 1e-11;
  auto simulate = [&](const Eigen::VectorXd& q) {
    return rollout(sim, problem->rest_state, problem->rest_state, param.controls(q));
  };
  const Trajectory tr = simulate(z);
  ASSERT_TRUE(tr.ok()) << testing::describe(tr);
  if (upright_only) {
    ASSERT_GT(evaluate_objective(*model, tr, problem->targets, g).term("upright"), 0) << "the term is on";
  }
  auto jac = trajectory_sensitivities(model, tr, param);
  ASSERT_TRUE(jac.ok()) << jac.error().message;
  Eigen::VectorXd grad;
  Eigen::MatrixXd H;
  objective_derivatives(*model, tr, *jac, problem->targets, g, grad, H);
  auto value = [&](const Eigen::VectorXd& q) {
    return Eigen::VectorXd::Constant(1, evaluate_objective(*model, simulate(q), problem->targets, g).total);
  };
  const Eigen::VectorXd fd = fd_jacobian(value, z, 1e-7).transpose();
  EXPECT_LT(relative_error(grad, fd), 1e-5) << "analytic " << grad.transpose() << "\nfd " << fd.transpose();
  // the adjoint method gives the same gradient
  auto adj = objective_adjoint_gradient(model, tr, param, problem->targets, g);
  ASSERT_TRUE(adj.ok()) << adj.error().message;
  EXPECT_LT(relative_error(*adj, fd), 1e-5) << "adjoint " << adj->transpose() << "\nfd " << fd.transpose();
  EXPECT_LT(relative_error(*adj, grad), 1e-8);
  // the Gauss-Newton matrix is symmetric positive semi-definite
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff(), -1e-9 * H.norm());
  if (offset_free) {  // the Gauss-Newton matrix is (J - Jbar)^T W (J - Jbar) summed over the steps
    const double L2 = model->body_length * model->body_length;
    const int K = tr.steps();
    Eigen::MatrixXd Jbar = Eigen::MatrixXd::Zero(3, grad.size());
    for (int k = 1; k <= K; ++k) Jbar += jac->com[k - 1] / K;
    Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(grad.size(), grad.size());
    for (int k = 1; k <= K; ++k) {
      Eigen::MatrixXd D = jac->com[k - 1] - Jbar;
      D.row(1) = jac->com[k - 1].row(1) * std::sqrt(g.com_height_weight / std::max(g.com_weight, 1e-300));
      expected += (2 * g.com_weight / L2) * D.transpose() * D;
    }
    Eigen::MatrixXd Hcom;  // the COM term's part alone
    GaitSettings only_com = g;
    only_com.heading_weight = 0;
    only_com.slack_weight = 0;
    only_com.tilt_weight = 0;
    Eigen::VectorXd unused;
    objective_derivatives(*model, tr, *jac, problem->targets, only_com, unused, Hcom);
    EXPECT_LT((Hcom - expected).norm(), 1e-10 * expected.norm());
  }
}

TEST(Optimizer, ObjectiveGradientMatchesFiniteDifferences) { check_objective_gradient(0.0); }
TEST(Optimizer, ObjectiveGradientWithHeightWeightMatchesFiniteDifferences) { check_objective_gradient(0.7); }
TEST(Optimizer, ObjectiveGradientWithHeadingOnAnArcMatchesFiniteDifferences) { check_objective_gradient(0.0, 0.5); }
TEST(Optimizer, ObjectiveGradientWithAFreeComOffsetMatchesFiniteDifferences) { check_objective_gradient(0.3, 0.5, true); }
TEST(Optimizer, TheUprightTermsGradientMatchesFiniteDifferences) { check_objective_gradient(0.0, 0.0, false, true); }
// under the Coulomb law (whose steps' Jacobians are not symmetric: sim/step_jacobian.hpp) the
// forward and the adjoint gradient agree, and match central differences of whole rollouts
// along random directions of z
TEST(Optimizer, TheObjectiveGradientUnderCoulombFrictionMatchesFiniteDifferences) {
  const TripodSetup t([](RobotSpec& s) {
    s.ground.friction_model = FrictionModel::kCoulomb;
    s.ground.coulomb_friction = 0.6;
  });
  ASSERT_TRUE(t.problem.ok()) << t.problem.error().message;
  ASSERT_TRUE(t.model->coulomb);
  GaitSettings g = t.gait;
  g.com_height_weight = 0.3;
  const ControlParameterization& param = t.param;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> pick(0.0, 0.01);
  Eigen::VectorXd z(param.num_parameters());
  for (int p = 0; p < z.size(); ++p) z[p] = pick(rng);
  Simulator sim(t.model);
  sim.options().tolerance = 1e-11;
  auto simulate = [&](const Eigen::VectorXd& q) {
    return rollout(sim, t.problem->rest_state, t.problem->rest_state, param.controls(q));
  };
  const Trajectory tr = simulate(z);
  ASSERT_TRUE(tr.ok()) << testing::describe(tr);
  auto jac = trajectory_sensitivities(t.model, tr, param);
  ASSERT_TRUE(jac.ok()) << jac.error().message;
  Eigen::VectorXd grad;
  Eigen::MatrixXd H;
  objective_derivatives(*t.model, tr, *jac, t.problem->targets, g, grad, H);
  auto adj = objective_adjoint_gradient(t.model, tr, param, t.problem->targets, g);
  ASSERT_TRUE(adj.ok()) << adj.error().message;
  EXPECT_LT(relative_error(*adj, grad), 1e-8);
  for (int d = 0; d < 2; ++d) {
    Eigen::VectorXd v = Eigen::VectorXd::Random(z.size()).normalized();
    const double e = 1e-7;
    auto f = [&](double s) { return evaluate_objective(*t.model, simulate(z + s * v), t.problem->targets, g).total; };
    const double fd = (f(e) - f(-e)) / (2 * e), analytic = grad.dot(v);
    EXPECT_NEAR(analytic, fd, 1e-5 * std::max(std::abs(fd), grad.norm() * 1e-3)) << "direction " << d;
  }
}

// with a free offset, the COM term sees the path's shape and speed, not where along it the
// robot stands: shifting the target horizontally leaves it unchanged, and a trajectory that
// follows a shifted copy of the target exactly scores zero
TEST(Optimizer, AFreeComOffsetIgnoresAConstantHorizontalShift) {
  const TripodSetup t;
  ASSERT_TRUE(t.problem.ok());
  GaitSettings g = t.gait;
  g.com_offset_free = true;
  g.heading_weight = 0;
  g.slack_weight = 0;
  Simulator sim(t.model);
  const Trajectory tr = rollout(sim, t.problem->rest_state, t.problem->rest_state,
                                t.param.controls(Eigen::VectorXd::Constant(t.param.num_parameters(), 0.004)));
  ASSERT_TRUE(tr.ok()) << testing::describe(tr);
  std::vector<Eigen::Vector3d> shifted = t.problem->targets, traced(tr.steps());
  for (auto& p : shifted) p += Eigen::Vector3d(0.031, 0, -0.017);
  const double base = evaluate_objective(*t.model, tr, t.problem->targets, g).total;
  EXPECT_GT(base, 0);
  EXPECT_NEAR(evaluate_objective(*t.model, tr, shifted, g).total, base, 1e-12 * base);
  g.com_offset_free = false;
  EXPECT_GT(evaluate_objective(*t.model, tr, shifted, g).total, 2 * base);
  g.com_offset_free = true;
  for (int k = 1; k <= tr.steps(); ++k) {
    traced[k - 1] = center_of_mass(*t.model, tr.states[k]) + Eigen::Vector3d(0.05, 0, 0.02);
  }
  EXPECT_LT(evaluate_objective(*t.model, tr, traced, g).total, 1e-20);
}

TEST(Optimizer, AcceptsOnlyDecreaseAndRespectsBounds) {
  const TripodSetup t;
  ASSERT_TRUE(t.problem.ok());
  [[maybe_unused]] const auto& model = t.model;
  [[maybe_unused]] const GaitSettings& g = t.gait;
  const auto& problem = t.problem;
  const ControlParameterization& param = t.param;
  OptimizerOptions opt;
  opt.max_iterations = 3;
  int reports = 0;
  opt.on_iteration = [&](const IterationReport&, const Eigen::VectorXd&, const Trajectory&) { ++reports; };
  auto res = optimize(*problem, param, Eigen::VectorXd::Constant(param.num_parameters(), 0.003), opt);
  ASSERT_TRUE(res.ok()) << res.error().message;
  EXPECT_EQ(reports, static_cast<int>(res->iterations.size()));
  expect_descent_within_bounds(*res, param);
  EXPECT_TRUE(res->controls.allFinite() && res->controls_post.allFinite());
  // zero-slack controls only ever take in slack
  EXPECT_TRUE((res->controls_post.array() >= res->controls.array() - 1e-15).all());
}

// Levenberg-Marquardt tries its dampings two at a time; every trial rollout starts from an
// exact Hessian, so the path taken does not depend on how many workers ran them
TEST(Optimizer, GaussNewtonGivesTheSameResultOnOneAndTwoWorkers) {
  const TripodSetup t;
  ASSERT_TRUE(t.problem.ok());
  const ControlParameterization& param = t.param;
  std::vector<OptimizationResult> runs;
  for (int threads : {1, 2}) {
    OptimizerOptions opt;
    opt.max_iterations = 2;
    opt.sensitivity_threads = threads;
    auto res = optimize(*t.problem, param, Eigen::VectorXd::Constant(param.num_parameters(), 0.003), opt);
    ASSERT_TRUE(res.ok()) << res.error().message;
    expect_descent_within_bounds(*res, param);
    runs.push_back(*res);
  }
  ASSERT_EQ(runs[0].iterations.size(), runs[1].iterations.size());
  for (size_t i = 0; i < runs[0].iterations.size(); ++i) {
    EXPECT_EQ(runs[0].iterations[i].objective, runs[1].iterations[i].objective) << "iteration " << i;
    EXPECT_EQ(runs[0].iterations[i].line_search_trials, runs[1].iterations[i].line_search_trials) << "iteration " << i;
  }
  EXPECT_EQ(runs[0].z, runs[1].z);
}

TEST(Optimizer, LbfgsWithAdjointGradientsDecreasesTheObjective) {
  const TripodSetup t;
  ASSERT_TRUE(t.problem.ok());
  [[maybe_unused]] const auto& model = t.model;
  [[maybe_unused]] const GaitSettings& g = t.gait;
  const auto& problem = t.problem;
  const ControlParameterization& param = t.param;
  OptimizerOptions opt;
  opt.method = OptimizerMethod::kLbfgs;
  opt.max_iterations = 4;
  auto res = optimize(*problem, param, Eigen::VectorXd::Constant(param.num_parameters(), 0.003), opt);
  ASSERT_TRUE(res.ok()) << res.error().message;
  expect_descent_within_bounds(*res, param);
}

// after a Gauss-Newton iteration that lowers the objective by less than quasi_newton_below,
// the remaining iterations are L-BFGS's (with 1, any decrease is "less": the switch comes
// after the first); with 0 Gauss-Newton keeps every iteration
TEST(Optimizer, GaussNewtonHandsOverToLbfgsWhenItCrawls) {
  const TripodSetup t;
  ASSERT_TRUE(t.problem.ok());
  const ControlParameterization& param = t.param;
  const Eigen::VectorXd z0 = Eigen::VectorXd::Constant(param.num_parameters(), 0.003);
  OptimizerOptions opt;
  opt.max_iterations = 3;
  opt.relative_tolerance = 0;
  opt.quasi_newton_below = 1.0;
  auto res = optimize(*t.problem, param, z0, opt);
  ASSERT_TRUE(res.ok()) << res.error().message;
  expect_descent_within_bounds(*res, param);
  ASSERT_GE(res->iterations.size(), 3u) << res->stop_message();
  EXPECT_FALSE(res->iterations[1].quasi_newton);  // iteration 1: Gauss-Newton, with sensitivities
  EXPECT_GT(res->iterations[1].sensitivity_seconds, 0);
  for (size_t i = 2; i < res->iterations.size(); ++i) EXPECT_TRUE(res->iterations[i].quasi_newton) << "iteration " << i;
  EXPECT_LT(res->iterations.back().objective, res->iterations[1].objective);  // L-BFGS went on decreasing

  opt.quasi_newton_below = 0;
  auto gn = optimize(*t.problem, param, z0, opt);
  ASSERT_TRUE(gn.ok()) << gn.error().message;
  for (const IterationReport& r : gn->iterations) EXPECT_FALSE(r.quasi_newton) << "iteration " << r.iteration;
  EXPECT_EQ(gn->iterations[1].objective, res->iterations[1].objective);  // the same first Gauss-Newton step
}

TEST(Optimizer, CancellationStopsBeforeTheFirstIteration) {
  const TripodSetup t;
  ASSERT_TRUE(t.problem.ok());
  const ControlParameterization& param = t.param;
  const Eigen::VectorXd z0 = Eigen::VectorXd::Constant(param.num_parameters(), 0.003);
  // cancelled during the initial rollout: there is nothing to keep
  {
    std::atomic<bool> cancel{true};
    OptimizerOptions opt;
    opt.cancel = &cancel;
    auto res = optimize(*t.problem, param, z0, opt);
    ASSERT_FALSE(res.ok());
    EXPECT_EQ(res.error().code, ErrorCode::kCancelled);
  }
  // cancelled once the initial rollout is reported: its result is kept
  {
    std::atomic<bool> cancel{false};
    OptimizerOptions opt;
    opt.cancel = &cancel;
    opt.on_iteration = [&](const IterationReport& r, const Eigen::VectorXd&, const Trajectory&) {
      if (r.iteration == 0) cancel = true;
    };
    auto res = optimize(*t.problem, param, z0, opt);
    ASSERT_TRUE(res.ok()) << res.error().message;
    EXPECT_EQ(res->stop, OptimizerStop::kCancelled);
    EXPECT_EQ(res->iterations.size(), 1u);
    EXPECT_TRUE(res->trajectory.ok());
  }
}

// a target path that turns by more than OptimizerOptions::turn_per_stage_deg: after the
// direct run, a continuation from the same start, each earlier stage on a partly turned
// path handing its result on, the last on the gait's own targets; the lower objective of
// the direct run and the last stage is kept, measured on the gait's own targets
TEST(Optimizer, ASharpTurnIsAlsoApproachedInStagesAndTheBetterResultKept) {
  const TripodSetup t;
  ASSERT_TRUE(t.problem.ok());
  GaitSettings g = t.gait;  // a right arc sweeping 100 degrees over the two cycles
  g.target.kind = TargetPath::Kind::kArc;
  g.target.turn_left = false;
  g.target.radius = g.target.speed * 2 * g.timing.cycle_steps * t.model->time_step / (100 * M_PI / 180);
  auto problem = make_problem(t.model, g);
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  const double turn = target_turn_deg(problem->targets);
  ASSERT_LT(turn, -90);
  ASSERT_GT(turn, -100);
  const ControlParameterization& param = t.param;
  const Eigen::VectorXd z0 = Eigen::VectorXd::Constant(param.num_parameters(), 0.003);
  OptimizerOptions opt;
  opt.max_iterations = 1;
  opt.turn_per_stage_deg = 45;
  std::vector<IterationReport> seen;
  opt.on_iteration = [&](const IterationReport& r, const Eigen::VectorXd&, const Trajectory&) { seen.push_back(r); };
  auto res = optimize(*problem, param, z0, opt);
  ASSERT_TRUE(res.ok()) << res.error().message;
  // 45 degrees a stage: three, turning a third, two thirds and all of the path's turn
  ASSERT_TRUE(res->continuation.has_value());
  const ContinuationReport& c = *res->continuation;
  ASSERT_EQ(c.stages.size(), 3u);
  EXPECT_NEAR(c.stages[0].target_turn_deg, turn / 3, 1e-9);
  EXPECT_NEAR(c.stages[1].target_turn_deg, 2 * turn / 3, 1e-9);
  EXPECT_DOUBLE_EQ(c.stages[2].target_turn_deg, turn);
  for (const ContinuationStage& st : c.stages) {
    EXPECT_GE(st.iterations, 0);
    EXPECT_TRUE(std::isfinite(st.objective) && std::isfinite(st.heading_change_deg));
    EXPECT_GT(st.seconds, 0);
  }
  EXPECT_TRUE(c.failure.empty()) << c.failure;
  // the kept result is the better of the two, on the gait's own targets
  EXPECT_DOUBLE_EQ(res->objective.total, std::min(c.direct_objective, c.stages[2].objective));
  EXPECT_EQ(c.kept, c.stages[2].objective < c.direct_objective);
  EXPECT_DOUBLE_EQ(res->objective.total, evaluate_objective(*t.model, res->trajectory, problem->targets, g).total);
  EXPECT_TRUE((res->z.array() >= param.lower_bounds().array()).all() && (res->z.array() <= param.upper_bounds().array()).all());
  // every run was reported live from its iteration 0, in order: direct (0), then stages 1-3
  ASSERT_FALSE(seen.empty());
  int stage = -1;
  for (const IterationReport& r : seen) {
    EXPECT_EQ(r.stages, 3);
    if (r.iteration == 0) {
      EXPECT_EQ(r.stage, ++stage);
    }
    EXPECT_EQ(r.stage, stage);
  }
  EXPECT_EQ(stage, 3);
  // the result's iterations are the kept run's
  const int kept = c.kept ? 3 : 0;
  ASSERT_FALSE(res->iterations.empty());
  for (const IterationReport& r : res->iterations) EXPECT_EQ(r.stage, kept);
  EXPECT_EQ(res->iterations.size(), static_cast<size_t>(std::count_if(seen.begin(), seen.end(), [&](const IterationReport& r) {
              return r.stage == kept;
            })));
  // the direct run is what optimizing without the continuation gives
  opt.turn_per_stage_deg = 0;
  seen.clear();
  auto direct = optimize(*problem, param, z0, opt);
  ASSERT_TRUE(direct.ok()) << direct.error().message;
  EXPECT_FALSE(direct->continuation.has_value());
  for (const IterationReport& r : seen) EXPECT_EQ(r.stages, 1);
  EXPECT_DOUBLE_EQ(direct->objective.total, c.direct_objective);
  // and a path that turns less than a stage runs only that
  opt.turn_per_stage_deg = 120;
  auto one = optimize(*problem, param, z0, opt);
  ASSERT_TRUE(one.ok()) << one.error().message;
  EXPECT_FALSE(one->continuation.has_value());
  EXPECT_DOUBLE_EQ(one->objective.total, c.direct_objective);
}

// a cancel during the continuation keeps the direct run's result, marked cancelled
TEST(Optimizer, ACancelledContinuationKeepsTheDirectRunsResult) {
  const TripodSetup t;
  ASSERT_TRUE(t.problem.ok());
  GaitSettings g = t.gait;
  g.target.kind = TargetPath::Kind::kArc;
  g.target.radius = g.target.speed * 2 * g.timing.cycle_steps * t.model->time_step / (90 * M_PI / 180);
  auto problem = make_problem(t.model, g);
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  const ControlParameterization& param = t.param;
  std::atomic<bool> cancel{false};
  OptimizerOptions opt;
  opt.max_iterations = 2;
  opt.cancel = &cancel;
  opt.on_iteration = [&](const IterationReport& r, const Eigen::VectorXd&, const Trajectory&) {
    if (r.stage == 1 && r.iteration == 0) cancel = true;
  };
  auto res = optimize(*problem, param, Eigen::VectorXd::Constant(param.num_parameters(), 0.003), opt);
  ASSERT_TRUE(res.ok()) << res.error().message;
  EXPECT_EQ(res->stop, OptimizerStop::kCancelled);
  ASSERT_TRUE(res->continuation.has_value());
  EXPECT_FALSE(res->continuation->kept);
  ASSERT_FALSE(res->iterations.empty());
  EXPECT_EQ(res->iterations.back().stage, 0);
  EXPECT_DOUBLE_EQ(res->objective.total, res->continuation->direct_objective);
  EXPECT_DOUBLE_EQ(res->objective.total, evaluate_objective(*t.model, res->trajectory, problem->targets, g).total);
}

TEST(Optimizer, NonFiniteStartIsRefused) {
  const TripodSetup t;
  ASSERT_TRUE(t.problem.ok());
  [[maybe_unused]] const auto& model = t.model;
  [[maybe_unused]] const GaitSettings& g = t.gait;
  const auto& problem = t.problem;
  const ControlParameterization& param = t.param;
  Eigen::VectorXd z = Eigen::VectorXd::Constant(param.num_parameters(), 0.003);
  z[1] = std::nan("");
  EXPECT_FALSE(optimize(*problem, param, z).ok());
}

}  // namespace
}  // namespace sinew
