// Hostile scenes: random small robots under huge time steps, very stiff or nearly
// incompressible material, extreme cable pulls, steep inclines and huge gravity.
// Every step either converges or reports why it did not, within the iteration cap;
// no accepted state has an inverted tet or a NaN; nothing non-finite is written.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include <Eigen/LU>

#include "../test_robots.hpp"
#include "io/trajectory_io.hpp"

namespace sinew {
namespace {

// smallest det of the deformed edge matrix over all tets, relative to its rest value
// (det F = det Ds / det Dm; computed here, independently of the energy code)
double min_det_f(const Model& m, const Eigen::VectorXd& x) {
  double worst = std::numeric_limits<double>::infinity();
  for (Eigen::Index t = 0; t < m.mesh.tets.rows(); ++t) {
    Eigen::Matrix3d Ds, Dm;
    for (int c = 0; c < 3; ++c) {
      Ds.col(c) = x.segment<3>(3 * m.mesh.tets(t, c + 1)) - x.segment<3>(3 * m.mesh.tets(t, 0));
      Dm.col(c) = (m.mesh.nodes.row(m.mesh.tets(t, c + 1)) - m.mesh.nodes.row(m.mesh.tets(t, 0))).transpose();
    }
    worst = std::min(worst, Ds.determinant() / Dm.determinant());
  }
  return worst;
}

struct Scene {
  std::string text;
  testing::BoxRobot robot;
  Eigen::MatrixXd controls;
};

Scene random_scene(std::mt19937& rng, int index) {
  auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto log_uni = [&](double lo, double hi) { return std::exp(uni(std::log(lo), std::log(hi))); };
  auto pick = [&](std::initializer_list<double> v) {
    return *(v.begin() + std::uniform_int_distribution<size_t>(0, v.size() - 1)(rng));
  };
  Scene s;
  const Eigen::Vector3d size(uni(0.02, 0.08), uni(0.01, 0.04), uni(0.01, 0.04));
  const int nx = std::uniform_int_distribution<int>(2, 5)(rng);
  s.robot = testing::make_box_robot(size, nx, 2, 2, true, uni(0.0, 0.02));
  RobotSpec& spec = s.robot.spec;
  spec.material.youngs_modulus = log_uni(1e3, 1e9);  // foam to stiff plastic
  spec.material.poisson_ratio = pick({0.0, 0.3, 0.45, 0.49, 0.499});
  spec.material.density = log_uni(10, 3000);
  spec.simulation.time_step = pick({0.001, 0.033, 0.1, 0.5, 1.0});
  spec.simulation.gravity = pick({9.81, 100.0, 1000.0});
  spec.ground.incline_deg = pick({0.0, 30.0, 60.0, 80.0, -80.0});
  spec.ground.friction = log_uni(1e-2, 1e4);
  spec.ground.stiffness = log_uni(1e2, 1e7);
  spec.cables[0].stiffness = log_uni(10, 1e7);
  // extreme pulls: up to the whole body length (past the cable's own 0.8 of it), in one step
  // or ramped; the motor's bounds stay within the cable, which compile requires, and the
  // controls played ignore them
  MotorSpec& motor = spec.motors[0];
  const double pull = uni(0.2, 1.0) * size.x();
  motor.max_contraction = std::min(pull, 0.75 * size.x());
  motor.min_contraction = -0.2 * size.x();
  const int steps = std::uniform_int_distribution<int>(6, 14)(rng);
  s.controls.resize(steps, 1);
  const bool jump = rng() % 2 == 0;
  for (int k = 0; k < steps; ++k) s.controls(k, 0) = jump ? pull : pull * (k + 1) / steps;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "scene %d: %.0fx%.0fx%.0f mm (%d cells), E %.3g Pa, nu %.3f, rho %.3g, h %.3g s, g %.4g, incline %.0f, "
                "friction %.3g, ground k %.3g, cable k %.3g, pull %.0f%% %s",
                index, 1e3 * size.x(), 1e3 * size.y(), 1e3 * size.z(), nx * 4, spec.material.youngs_modulus,
                spec.material.poisson_ratio, spec.material.density, spec.simulation.time_step,
                spec.simulation.gravity, spec.ground.incline_deg, spec.ground.friction, spec.ground.stiffness,
                spec.cables[0].stiffness, 100 * pull / size.x(), jump ? "at once" : "ramped");
  s.text = buf;
  return s;
}

TEST(HostileScenes, EveryStepConvergesOrSaysWhyAndNoStateIsInvertedOrNaN) {
  std::mt19937 rng(6);
  constexpr int kScenes = 120;
  std::map<std::string, int> outcomes;
  int steps_total = 0, runs_completed = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kScenes; ++i) {
    Scene s = random_scene(rng, i);
    ASSERT_TRUE(validate_robot(s.robot.spec).ok()) << s.text << ": " << validate_robot(s.robot.spec).error().message;
    auto model = testing::compile_or_die(s.robot.spec, s.robot.mesh);
    ASSERT_TRUE(model) << s.text;
    Simulator sim(model);
    const int cap = sim.options().max_iterations;
    RolloutOptions ro;
    ro.stop_on_failure = false;  // keep going from the best iterate: later steps must stay sane too
    const Eigen::VectorXd x0 = model->rest_positions();
    const Trajectory tr = rollout(sim, x0, x0, s.controls, ro);
    ASSERT_EQ(tr.steps(), s.controls.rows()) << s.text;
    for (int k = 0; k <= tr.steps(); ++k) {
      ASSERT_TRUE(tr.states[k].allFinite()) << s.text << ": NaN in state " << k;
      ASSERT_GT(min_det_f(*model, tr.states[k]), 0.0) << s.text << ": inverted tet in state " << k;
    }
    bool all_converged = true;
    for (const StepReport& r : tr.reports) {
      ++steps_total;
      ++outcomes[to_string(r.status)];
      all_converged &= succeeded(r.status);
      EXPECT_LE(r.factorizations, 4 * cap) << s.text;  // past the cap only while the residual falls
      EXPECT_LE(r.iterations, 20 * cap) << s.text;
      EXPECT_TRUE(std::isfinite(r.residual) || r.status == StepStatus::kNonFinite) << s.text;
      if (succeeded(r.status)) {
        EXPECT_LE(r.residual, sim.options().tolerance) << s.text;
      }
    }
    runs_completed += all_converged;
    EXPECT_EQ(tr.failed_step < 0, all_converged) << s.text;

    // what is written is finite and reads back
    const TrajectoryRecord rec = make_trajectory_record(*model, tr, "hostile.json", tr.steps());
    const std::string json = trajectory_to_json(rec);
    EXPECT_EQ(json.find("null"), std::string::npos) << s.text << ": a non-finite value was written";
    EXPECT_EQ(json.find("nan"), std::string::npos) << s.text;
    auto back = parse_trajectory_json(json);
    ASSERT_TRUE(back.ok()) << s.text << ": " << back.error().message;
    for (const auto& x : back->states) ASSERT_TRUE(x.allFinite()) << s.text;
    if (::testing::Test::HasFailure()) {
      std::printf("%s\n", s.text.c_str());
      break;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("hostile scenes: %d runs, %d steps, %d runs converged at every step, %.1f s\n", kScenes, steps_total,
              runs_completed, seconds);
  for (const auto& [status, n] : outcomes) std::printf("  %5d steps %s\n", n, status.c_str());
}

}  // namespace
}  // namespace sinew
