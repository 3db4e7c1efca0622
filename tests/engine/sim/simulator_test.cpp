// The time stepper against analytic solutions nobody here wrote: free fall,
// a block on a frictionless incline, friction holding it, a cantilever beam
// against Euler-Bernoulli, and uniaxial neo-Hookean stretch.
#include "sim/simulator.hpp"

#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "energy/elastic.hpp"
#include "sim/rollout.hpp"

namespace sinew {
namespace {

std::shared_ptr<Model> mutable_copy(const std::shared_ptr<const Model>& m) { return std::make_shared<Model>(*m); }

TEST(Simulator, FreeFallMatchesExactDiscreteSolution) {
  auto robot = testing::make_box_robot({0.04, 0.02, 0.02}, 4, 2, 2, false, 0.5);
  robot.spec.ground.enabled = false;
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  Simulator sim(model);
  const Eigen::VectorXd x0 = model->rest_positions();
  const int K = 30;
  const Trajectory tr = rollout(sim, x0, x0, Eigen::MatrixXd::Zero(K, 0));
  ASSERT_TRUE(tr.ok());
  // x_k - 2 x_{k-1} + x_{k-2} = h^2 g with x_{-1} = x_0:  x_k = x_0 + h^2 g k (k + 1) / 2
  const double h = model->time_step;
  for (int k = 1; k <= K; ++k) {
    const Eigen::Vector3d expected = center_of_mass(*model, x0) + h * h * model->gravity * k * (k + 1) / 2.0;
    EXPECT_LT((center_of_mass(*model, tr.states[k]) - expected).norm(), 1e-9) << "step " << k;
  }
  // a rigid translation: no deformation
  EXPECT_NEAR(min_volume_ratio(*model, tr.states[K]), 1.0, 1e-9);
}

// a block resting on a ground tilted by theta (gravity rotated about z): it first
// settles on flat ground, so friction sees the normal force from the first step
Trajectory slide(double incline_deg, double friction, int steps, std::shared_ptr<const Model>* model_out = nullptr,
                 double coulomb = -1, double slip_speed = 1e-4) {
  auto robot = testing::make_box_robot({0.04, 0.02, 0.02}, 4, 2, 2, false, 0.0);
  robot.spec.ground.friction = friction;
  if (coulomb >= 0) {  // the smoothed Coulomb law with this coefficient instead
    robot.spec.ground.friction_model = FrictionModel::kCoulomb;
    robot.spec.ground.coulomb_friction = coulomb;
    robot.spec.ground.coulomb_slip_speed = slip_speed;
  }
  auto flat = testing::compile_or_die(robot.spec, robot.mesh);
  Simulator flat_sim(flat);
  const SettleResult rest = settle(flat_sim, flat->rest_positions());
  EXPECT_EQ(rest.status, StepStatus::kConverged);
  robot.spec.ground.incline_deg = incline_deg;
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  if (model_out) *model_out = model;
  Simulator sim(model);
  return rollout(sim, rest.x, rest.x, Eigen::MatrixXd::Zero(steps, 0));
}

TEST(Simulator, BlockOnFrictionlessInclineAcceleratesAtGSinTheta) {
  const double theta = 20.0;
  std::shared_ptr<const Model> model;
  const Trajectory tr = slide(theta, 0.0, 60, &model);
  ASSERT_TRUE(tr.ok()) << testing::describe(tr);
  // COM acceleration along the incline from second differences over the last 40 steps
  const int K = 60, n = 20;
  const double h = model->time_step;
  const double xa = center_of_mass(*model, tr.states[K])[0], xb = center_of_mass(*model, tr.states[K - n])[0],
               xc = center_of_mass(*model, tr.states[K - 2 * n])[0];
  const double accel = (xa - 2 * xb + xc) / (n * h * n * h);
  const double expected = -9.81 * std::sin(theta * M_PI / 180);
  EXPECT_NEAR(accel / expected, 1.0, 0.005) << "accel " << accel << " expected " << expected;
  // and it stays on the ground (no sinking through, no flying off)
  const Eigen::Vector3d com = center_of_mass(*model, tr.states[K]);
  EXPECT_NEAR(com[1], 0.01, 0.002);
}

TEST(Simulator, HighFrictionHoldsBlockOnIncline) {
  std::shared_ptr<const Model> model;
  const int K = 100;
  const Trajectory stuck = slide(20.0, 1e5, K, &model);
  ASSERT_TRUE(stuck.ok()) << testing::describe(stuck);
  const double moved = std::abs(center_of_mass(*model, stuck.states[K])[0] - center_of_mass(*model, stuck.states[0])[0]);
  const Trajectory free = slide(20.0, 0.0, K);
  ASSERT_TRUE(free.ok()) << testing::describe(free);
  const double slid = std::abs(center_of_mass(*model, free.states[K])[0] - center_of_mass(*model, free.states[0])[0]);
  EXPECT_LT(moved, 1e-3);          // under a millimetre in 3.3 s
  EXPECT_LT(moved, 1e-3 * slid);   // while the frictionless block slides metres
}

// Coulomb's law: a block on an incline holds while tan(theta) < mu (smoothed: it creeps
// below the slip speed, so under 0.1 mm in 3 s at a slip speed of 1e-5 m/s up to near the
// limit angle, and at the default 1e-4 m/s on a 12 degree slope)
TEST(Simulator, CoulombFrictionHoldsBlockBelowItsAngle) {
  const double mu = 0.6;  // holds up to atan(0.6) = 31 degrees
  const int K = 91;       // 3 s
  for (double theta : {12.0, 20.0, 28.0}) {
    std::shared_ptr<const Model> model;
    const Trajectory tr = slide(theta, 0.0, K, &model, mu, 1e-5);
    ASSERT_TRUE(tr.ok()) << testing::describe(tr);
    const double crept = (center_of_mass(*model, tr.states[K]) - center_of_mass(*model, tr.states[5])).norm();
    EXPECT_LT(crept, 1e-4) << theta << " deg: crept " << crept * 1e3 << " mm in 3 s";
  }
  std::shared_ptr<const Model> model;
  const Trajectory tr = slide(12.0, 0.0, K, &model, mu);
  ASSERT_TRUE(tr.ok()) << testing::describe(tr);
  const double crept = (center_of_mass(*model, tr.states[K]) - center_of_mass(*model, tr.states[5])).norm();
  EXPECT_LT(crept, 1e-4) << "default slip speed, 12 deg: crept " << crept * 1e3 << " mm in 3 s";
  // the paper's viscous law at its default cannot hold it at all
  const Trajectory viscous = slide(12.0, 50.0, K, &model);
  ASSERT_TRUE(viscous.ok()) << testing::describe(viscous);
  EXPECT_GT((center_of_mass(*model, viscous.states[K]) - center_of_mass(*model, viscous.states[5])).norm(), 10 * crept);
}

// ... and slides with acceleration g (sin(theta) - mu cos(theta)) beyond it
TEST(Simulator, CoulombFrictionSlidesAtGSinMinusMuCos) {
  for (double mu : {0.2, 0.4}) {
    const double theta = 30.0;  // tan 30 = 0.577
    std::shared_ptr<const Model> model;
    const int K = 60, n = 20;
    const Trajectory tr = slide(theta, 0.0, K, &model, mu);
    ASSERT_TRUE(tr.ok()) << testing::describe(tr);
    const double h = model->time_step;
    const double xa = center_of_mass(*model, tr.states[K])[0], xb = center_of_mass(*model, tr.states[K - n])[0],
                 xc = center_of_mass(*model, tr.states[K - 2 * n])[0];
    const double accel = (xa - 2 * xb + xc) / (n * h * n * h);
    const double t = theta * M_PI / 180;
    const double expected = -9.81 * (std::sin(t) - mu * std::cos(t));
    EXPECT_NEAR(accel / expected, 1.0, 0.02) << "mu " << mu << ": accel " << accel << " expected " << expected;
  }
}

// cantilever of length L, square section a, clamped at x = 0, sagging under gravity
double cantilever_sag(int nx, int na, double* expected) {
  const double L = 0.1, a = 0.01, E = 1e8, rho = 1000, g = 9.81;
  RobotSpec spec;
  spec.name = "beam";
  spec.body.tet_mesh_path = "inline";
  spec.material = {E, 0.0, rho};
  spec.ground.enabled = false;
  spec.simulation.gravity = g;
  const TetMesh mesh = make_box_tets({L, a, a}, nx, na, na);
  auto compiled = testing::compile_or_die(spec, mesh);
  auto model = mutable_copy(compiled);
  model->pinned.assign(model->num_dofs(), 0);
  for (int i = 0; i < model->num_nodes(); ++i)
    if (mesh.nodes(i, 0) < 1e-12)
      for (int d = 0; d < 3; ++d) model->pinned[3 * i + d] = 1;
  Simulator sim(model);
  Eigen::VectorXd x = model->rest_positions();
  const StepReport r = sim.solve_static(Eigen::VectorXd::Zero(0), x);
  EXPECT_EQ(r.status, StepStatus::kConverged);
  // mean vertical displacement of the tip face
  double sag = 0;
  int count = 0;
  for (int i = 0; i < model->num_nodes(); ++i)
    if (mesh.nodes(i, 0) > L - 1e-12) {
      sag += mesh.nodes(i, 1) - x[3 * i + 1];
      ++count;
    }
  // Euler-Bernoulli: q L^4 / (8 E I), q = rho g a^2, I = a^4 / 12
  *expected = rho * g * a * a * std::pow(L, 4) / (8 * E * std::pow(a, 4) / 12);
  return sag / count;
}

TEST(Simulator, CantileverConvergesToEulerBernoulli) {
  double expected = 0;
  const double coarse = cantilever_sag(10, 1, &expected);
  const double medium = cantilever_sag(20, 2, &expected);
  const double fine = cantilever_sag(100, 10, &expected);
  const double e_coarse = std::abs(coarse / expected - 1), e_medium = std::abs(medium / expected - 1),
               e_fine = std::abs(fine / expected - 1);
  std::printf("cantilever sag / Euler-Bernoulli: %.4f (10x1x1), %.4f (20x2x2), %.4f (100x10x10)\n", coarse / expected,
              medium / expected, fine / expected);
  // coarse meshes are stiffer (numerical stiffening), and the error shrinks with refinement
  EXPECT_LT(coarse, expected);
  EXPECT_GT(e_coarse, e_medium);
  EXPECT_GT(e_medium, e_fine);
  EXPECT_LT(e_fine, 0.03);
}

TEST(Simulator, UniaxialStretchMatchesAnalyticNeoHookeanStress) {
  const double L = 0.01, E = 5e4, nu = 0.3, stretch = 1.3;
  RobotSpec spec;
  spec.name = "cube";
  spec.body.tet_mesh_path = "inline";
  spec.material = {E, nu, 48};
  spec.ground.enabled = false;
  spec.simulation.gravity = 0;
  const TetMesh mesh = make_box_tets({L, L, L}, 2, 2, 2);
  auto model = mutable_copy(testing::compile_or_die(spec, mesh));
  // symmetry planes x = 0, y = 0, z = 0 hold their normal coordinate; the face x = L is pulled to stretch * L
  model->pinned.assign(model->num_dofs(), 0);
  Eigen::VectorXd x = model->rest_positions();
  for (int i = 0; i < model->num_nodes(); ++i)
    for (int d = 0; d < 3; ++d) {
      if (mesh.nodes(i, d) < 1e-12) model->pinned[3 * i + d] = 1;
      if (d == 0 && mesh.nodes(i, 0) > L - 1e-12) {
        model->pinned[3 * i] = 1;
        x[3 * i] = stretch * L;
      }
    }
  Simulator sim(model);
  const StepReport r = sim.solve_static(Eigen::VectorXd::Zero(0), x);
  ASSERT_EQ(r.status, StepStatus::kConverged);

  // analytic: F = diag(s, t, t) with lateral traction free: mu (t - 1/t) + lambda ln(J) / t = 0
  const double mu = lame_mu(E, nu), lambda = lame_lambda(E, nu);
  double t = 1.0;
  for (int it = 0; it < 50; ++it) {
    const double J = stretch * t * t;
    const double f = mu * (t - 1 / t) + lambda * std::log(J) / t;
    const double df = mu * (1 + 1 / (t * t)) + lambda * (2 / (t * t) - std::log(J) / (t * t));
    t -= f / df;
  }
  const double P11 = mu * (stretch - 1 / stretch) + lambda * std::log(stretch * t * t) / stretch;

  // lateral stretch from the solution
  double width = 0;
  for (int i = 0; i < model->num_nodes(); ++i) width = std::max(width, x[3 * i + 1]);
  EXPECT_NEAR(width / L, t, 1e-6);
  // reaction force on the pulled face = elastic gradient there = P11 * A0
  Eigen::VectorXd g = Eigen::VectorXd::Zero(model->num_dofs());
  elastic_energy(*model, x, &g, nullptr);
  double force = 0;
  for (int i = 0; i < model->num_nodes(); ++i)
    if (mesh.nodes(i, 0) > L - 1e-12) force += g[3 * i];
  EXPECT_NEAR(force / (P11 * L * L), 1.0, 1e-6) << "force " << force << " analytic " << P11 * L * L;
}

TEST(Simulator, NonFiniteControlsAreReportedNotSimulated) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  Simulator sim(model);
  const Eigen::VectorXd x0 = model->rest_positions();
  Eigen::VectorXd x;
  Eigen::VectorXd u(1);
  u[0] = std::nan("");
  EXPECT_EQ(sim.step(x0, x0, u, x).status, StepStatus::kNonFinite);
  u[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sim.step(x0, x0, u, x).status, StepStatus::kNonFinite);
}

// a cancel ends the step being solved, not only the rollout between steps
TEST(Simulator, ACancelStopsNewtonInsideAStepAndEndsTheRollout) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  Simulator sim(model);
  std::atomic<bool> cancel{false};
  sim.options().cancel = &cancel;
  const Eigen::VectorXd x0 = model->rest_positions();
  Eigen::VectorXd x;
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(model->num_motors(), 0.005);
  EXPECT_EQ(sim.step(x0, x0, u, x).status, StepStatus::kConverged);  // not set: solved as usual
  cancel = true;
  const StepReport r = sim.step(x0, x0, u, x);
  EXPECT_EQ(r.status, StepStatus::kCancelled);
  EXPECT_STREQ(to_string(r.status), "cancelled");
  EXPECT_EQ(r.iterations, 0);
  EXPECT_TRUE(x.allFinite());
  const Trajectory tr = rollout(sim, x0, x0, Eigen::MatrixXd::Constant(10, model->num_motors(), 0.005));
  EXPECT_TRUE(tr.cancelled);
  EXPECT_FALSE(tr.ok());
  EXPECT_EQ(tr.steps(), 1);
  const SettleResult st = settle(sim, x0);
  EXPECT_TRUE(st.cancelled);
}

TEST(Simulator, NewtonNeverAcceptsAnInvertedTet) {
  // a violent cable pull in one huge step: every accepted state keeps all tets positive
  auto robot = testing::make_box_robot();
  robot.spec.cables[0].stiffness = 1e5;
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  Simulator sim(model);
  const Eigen::VectorXd x0 = model->rest_positions();
  Eigen::MatrixXd u = Eigen::MatrixXd::Constant(10, 1, 0.03);
  const Trajectory tr = rollout(sim, x0, x0, u, {}, ControlMode::kContraction);
  for (const auto& s : tr.states) EXPECT_GT(min_volume_ratio(*model, s), 0.0);
}

}  // namespace
}  // namespace sinew
