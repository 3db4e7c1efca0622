// Trajectory sensitivities dx/dz against central finite differences of whole rollouts.
#include "diff/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "diff/finite_difference.hpp"

namespace sinew {
namespace {

struct Rollout {
  Trajectory tr;
};

Trajectory run(const std::shared_ptr<const Model>& model, const ControlParameterization& param, const Eigen::VectorXd& z,
               const Eigen::VectorXd& x0) {
  Simulator sim(model);
  sim.options().tolerance = 1e-11;
  sim.options().max_iterations = 60;
  return rollout(sim, x0, x0, param.controls(z));
}

// max over steps of the relative error (eps: small enough that contact-switch
// nonlinearity does not dominate, large enough to stay above the noise of the
// Newton tolerance, 1e-11 of the robot's weight) of dx_k/dz (all parameters) against FD
double check_sensitivities(const std::shared_ptr<const Model>& model, const GaitTiming& timing, bool symmetric,
                           unsigned seed, int threads, int max_params = 1000, double eps = 1e-6) {
  Simulator settle_sim(model);
  const SettleResult rest = settle(settle_sim, model->rest_positions());
  EXPECT_EQ(rest.status, StepStatus::kConverged);
  const ControlParameterization param(*model, timing, symmetric);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pick(0.002, 0.008);
  Eigen::VectorXd z(param.num_parameters());
  for (int p = 0; p < z.size(); ++p) z[p] = pick(rng);

  const Trajectory base = run(model, param, z, rest.x);
  EXPECT_TRUE(base.ok()) << testing::describe(base);
  std::vector<Eigen::MatrixXd> X(base.steps() + 1);
  SensitivityOptions opt;
  opt.threads = threads;
  opt.on_state = [&](int k, const Eigen::MatrixXd& Xk) { X[k] = Xk; };
  auto jac = trajectory_sensitivities(model, base, param, opt);
  EXPECT_TRUE(jac.ok()) << (jac ? "" : jac.error().message);
  if (!jac) return 1.0;

  double worst = 0;
  Eigen::MatrixXd dx_all, fd_all;
  // fourth-order central differences: the rollout is strongly nonlinear in z
  // (contact switches), so the second-order stencil's truncation error dominates
  const int P = param.num_parameters(), stride = std::max(1, P / std::min(P, max_params));
  for (int p = 0; p < P; p += stride) {
    std::vector<Trajectory> t;
    for (double f : {1.0, -1.0, 2.0, -2.0}) {
      Eigen::VectorXd zq = z;
      zq[p] += f * eps;
      t.push_back(run(model, param, zq, rest.x));
      EXPECT_TRUE(t.back().ok()) << testing::describe(t.back());
    }
    auto d4 = [&](auto&& f) -> Eigen::VectorXd {
      const Eigen::VectorXd a = f(t[0]), b = f(t[1]), c = f(t[2]), d = f(t[3]);
      return (8.0 * (a - b) - (c - d)) / (12 * eps);
    };
    // relative error of the whole trajectory's column dx/dz_p (all steps stacked), and of its COM part
    double diff2 = 0, ref2 = 0, cdiff2 = 0, cref2 = 0;
    for (int k = 1; k <= base.steps(); ++k) {
      const Eigen::VectorXd fd = d4([&](const Trajectory& q) -> Eigen::VectorXd { return q.states[k]; });
      diff2 += (X[k].col(p) - fd).squaredNorm();
      ref2 += fd.squaredNorm();
      const Eigen::VectorXd fdc = d4([&](const Trajectory& q) -> Eigen::VectorXd { return center_of_mass(*model, q.states[k]); });
      cdiff2 += (jac->com[k - 1].col(p) - fdc).squaredNorm();
      cref2 += fdc.squaredNorm();
    }
    const double err = std::sqrt(diff2 / std::max(ref2, 1e-300)), cerr = std::sqrt(cdiff2 / std::max(cref2, 1e-300));
    if (std::getenv("SENS_DEBUG")) std::printf("parameter %d: dx/dz error %.3g, dCOM/dz error %.3g\n", p, err, cerr);
    worst = std::max({worst, err, cerr});
  }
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

std::shared_ptr<const Model> load(const std::string& name) {
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/" + name + ".json");
  EXPECT_TRUE(spec.ok());
  auto model = compile_model(*spec);
  EXPECT_TRUE(model.ok());
  return *model;
}

// whole rollouts of the shipped robots (a shortened gait: 4 prep + 2 x 12 cycle steps; every
// fourth parameter, to keep the suite fast: `check-derivatives` does all of them)
TEST(Sensitivity, TripodMatchesFiniteDifferences) {
  EXPECT_LT(check_sensitivities(load("tripod"), GaitTiming{4, 12, 4}, false, 5, 2, 4), 1e-5);
}

TEST(Sensitivity, SymmetricPuppyMatchesFiniteDifferences) {
  EXPECT_LT(check_sensitivities(load("puppy"), GaitTiming{4, 12, 4}, true, 7, 2, 4), 1e-5);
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
