// Issue 28 item 1, "Coulomb friction that converges": the acceptance checks, on the simplest
// case the smoothed Coulomb law (energy/contact.hpp) exists for, a block on an incline.
// Both are DISABLED_: they fail on this branch (see the comments) and document the target.
// Run them with
//   build/tests/test_physics --gtest_also_run_disabled_tests --gtest_filter='SimulatorCoulomb.*'
// (0.2 s and about 7 s in Release). SINEW_COULOMB_SLIP=S overrides the slip speed [m/s].
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "sim/rollout.hpp"

namespace sinew {
namespace {

void coulomb(RobotSpec& spec, double mu) {
  spec.ground.friction_model = FrictionModel::kCoulomb;
  spec.ground.coulomb_friction = mu;
  if (const char* s = std::getenv("SINEW_COULOMB_SLIP")) spec.ground.coulomb_slip_speed = std::atof(s);
}

// heading of the block's bottom front edge (nodes 0 and nx of a box mesh) in the ground plane
double yaw(const Eigen::VectorXd& x, int nx) {
  const Eigen::Vector3d e = x.segment<3>(3 * nx) - x.segment<3>(0);
  return std::atan2(-e[2], e[0]);
}

// The issue's block: 2 cm, E = 1 MPa, mu_c 0.5, 40 degrees, dropped at rest (no settling),
// 100 steps at the default 1/30 s. Fails at step 58 (iteration limit, 77 Newton iterations).
// Root cause, measured here: the block's yaw grows by about 1.22 a step once it slides
// (4.5e-5 rad at step 2, 0.07 at step 40, 1.26 at step 54), and Newton's linearized
// rotations of a stiff body then need tens of damped iterations. The friction uses each
// node's normal force from x^{k-1}; in a step the body turns by d_psi, so the front-heavy
// load (the friction's pitch moment, centroid delta = mu H / 2 ahead of the centre) is
// carried sideways by delta d_psi: a torque C delta d_psi that feeds the turn, against
// the friction's own yaw damping C r^2 omega / v, which vanishes as the speed grows. Per
// step the yaw rate grows by 1 + C delta h^2 / I = 1 + 3 mu^2 g cos(theta) H h^2 / L^2
// (1.31 for this block).
TEST(SimulatorCoulomb, Issue28StiffBlockSlidesDown40Degrees) {
  auto robot = testing::make_box_robot({0.02, 0.02, 0.02}, 2, 2, 2, false, 0.0);
  robot.spec.material.youngs_modulus = 1e6;
  coulomb(robot.spec, 0.5);
  robot.spec.ground.incline_deg = 40;
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  Simulator sim(model);
  const Eigen::VectorXd x0 = model->rest_positions();
  const Trajectory tr = rollout(sim, x0, x0, Eigen::MatrixXd::Zero(100, 0));
  for (int k = 0; k < static_cast<int>(tr.states.size()); k += 10)
    std::printf("step %3d: yaw %.3g rad, %d Newton iterations\n", k, yaw(tr.states[k], 2),
                k > 0 ? tr.reports[k - 1].iterations : 0);
  ASSERT_TRUE(tr.ok()) << testing::describe(tr);
  const double t = 40 * M_PI / 180, h = model->time_step;
  auto cx = [&](int k) { return center_of_mass(*model, tr.states[k])[0]; };
  const double accel = (cx(100) - 2 * cx(70) + cx(40)) / (30 * h * 30 * h);
  EXPECT_NEAR(accel / (-9.81 * (std::sin(t) - 0.5 * std::cos(t))), 1.0, 0.02);
}

struct BlockCase {
  double size, youngs, mu, theta_deg, h;
};
struct BlockOutcome {
  std::string failure;  // empty: every step converged
  double drift = 0;     // [m] of the centre of mass along the slope over the last 100 of 150 steps
  double accel_ratio = 0;  // measured over g (sin - mu cos), from second differences over 50 steps
  long steps = 0, iterations = 0, factorizations = 0;
};

// one cell of 6 tets, settled on flat ground, then the ground tilted (gravity turned), as
// Simulator.Coulomb* do: friction sees the normal force from the first step
BlockOutcome run_block(const BlockCase& c, int steps) {
  BlockOutcome out;
  auto robot = testing::make_box_robot({c.size, c.size, c.size}, 1, 1, 1, false, 0.0);
  robot.spec.material.youngs_modulus = c.youngs;
  coulomb(robot.spec, c.mu);
  robot.spec.simulation.time_step = c.h;
  auto flat = testing::compile_or_die(robot.spec, robot.mesh);
  Simulator flat_sim(flat);
  const SettleResult rest = settle(flat_sim, flat->rest_positions());
  if (rest.status != StepStatus::kConverged) return {"settling: " + std::string(to_string(rest.status))};
  robot.spec.ground.incline_deg = c.theta_deg;
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  Simulator sim(model);
  const Trajectory tr = rollout(sim, rest.x, rest.x, Eigen::MatrixXd::Zero(steps, 0));
  for (const auto& r : tr.reports) {
    ++out.steps;
    out.iterations += r.iterations;
    out.factorizations += r.factorizations;
  }
  if (!tr.ok()) {
    out.failure = "step " + std::to_string(tr.steps()) + ": " + to_string(tr.reports.back().status);
    return out;
  }
  const double t = c.theta_deg * M_PI / 180;
  const int K = steps, n = steps / 3;
  auto cx = [&](int k) { return center_of_mass(*model, tr.states[k])[0]; };
  out.drift = std::abs(cx(K) - cx(n));
  out.accel_ratio =
      (cx(K) - 2 * cx(K - n) + cx(K - 2 * n)) / (n * c.h * n * c.h) / (-9.81 * (std::sin(t) - c.mu * std::cos(t)));
  return out;
}

// 200 seeded blocks: 1-5 cm, 10 kPa-1 MPa (log-uniform), mu_c 0.2-1.0, 0-60 degrees, h 1/60-1/20
// s, 150 steps each. Below tan(theta) = mu the block holds (drift < 0.1 mm), above it slides at
// g (sin - mu cos) within 2%. On this branch, at the default slip speed (1e-4 m/s), 40 of them
// (seed 28): 8 fail, 7 by creep (0.11-0.27 mm at tan/mu 0.59-0.98: the smoothing creeps at up
// to the slip speed, 0.75 mm in 7.5 s) and one line search at step 8; at 1e-6 m/s, 8 of 200 fail
// by the iteration limit or the line search, at the onset of sliding (steps 4-12) or late in a
// fast slide (steps 80-126, the yaw growth above).
TEST(SimulatorCoulomb, TwoHundredRandomBlocksHoldOrSlide) {
  const int count = std::getenv("SINEW_COULOMB_BLOCKS") ? std::atoi(std::getenv("SINEW_COULOMB_BLOCKS")) : 200;
  std::mt19937 rng(28);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  int failures = 0;
  long steps = 0, iterations = 0;
  for (int i = 0; i < count; ++i) {
    const BlockCase c{uniform(0.01, 0.05), std::exp(uniform(std::log(1e4), std::log(1e6))), uniform(0.2, 1.0),
                      uniform(0, 60), 1.0 / uniform(20, 60)};
    if (const char* only = std::getenv("SINEW_COULOMB_BLOCK"); only && std::atoi(only) != i) continue;
    const BlockOutcome o = run_block(c, 150);
    steps += o.steps;
    iterations += o.iterations;
    const double ratio = std::tan(c.theta_deg * M_PI / 180) / c.mu;
    const bool holds = ratio < 1;
    const bool ok = o.failure.empty() && (holds ? o.drift < 1e-4 : std::abs(o.accel_ratio - 1) < 0.02);
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "block " << i << ": " << c.size * 100 << " cm, E " << c.youngs << " Pa, mu " << c.mu << ", "
                    << c.theta_deg << " deg (tan/mu " << ratio << "), h " << c.h << " s: "
                    << (o.failure.empty() ? "" : o.failure + "; ") << "drift " << o.drift * 1e3 << " mm, acceleration "
                    << o.accel_ratio << " x g (sin - mu cos)";
    }
  }
  std::printf("%d of %d blocks fail; %.2f Newton iterations a step\n", failures, count,
              steps ? double(iterations) / steps : 0.0);
}

}  // namespace
}  // namespace sinew
