// The shipped robots (robots/*.json): they load, their derivatives check out,
// the resting Puppy stays put, and the Tripod's centre leg does what its cables say.
#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "diff/finite_difference.hpp"
#include "energy/cable.hpp"
#include "energy/elastic.hpp"
#include "sim/rollout.hpp"

namespace sinew {
namespace {

TEST(Robots, ShippedRobotsMatchThePaper) {
  auto tripod = testing::load_shipped("tripod"), puppy = testing::load_shipped("puppy"), fine = testing::load_shipped("puppy_fine");
  ASSERT_TRUE(tripod && puppy && fine);
  EXPECT_NEAR(tripod->body_mass, 0.024, 1e-6);
  EXPECT_NEAR(tripod->motor_mass, 0.044, 1e-9);
  EXPECT_NEAR(tripod->body_length, 0.14, 1e-9);
  EXPECT_EQ(tripod->num_motors(), 2);
  EXPECT_NEAR(puppy->body_mass, 0.090, 1e-6);
  EXPECT_NEAR(puppy->motor_mass, 0.140, 1e-9);
  EXPECT_NEAR(puppy->body_length, 0.13, 1e-9);
  EXPECT_EQ(puppy->num_motors(), 8);
  EXPECT_EQ(puppy->cables.size(), 16u);
  EXPECT_GE(puppy->num_nodes(), 400);
  EXPECT_LE(puppy->num_nodes(), 800);
  EXPECT_GE(fine->num_nodes(), 2500);
  EXPECT_LE(fine->num_nodes(), 3500);
  for (int m = 0; m < puppy->num_motors(); ++m) EXPECT_EQ(puppy->motors[puppy->motors[m].mirror].mirror, m);
}

TEST(Robots, DerivativesOnTripodAndPuppy) {
  for (const char* name : {"tripod", "puppy"}) {
    auto model = testing::load_shipped(name);
    ASSERT_TRUE(model);
    DerivativeCheckOptions opt;
    opt.max_columns = 36;
    for (const auto& c : check_all_derivatives(*model, opt))
      EXPECT_TRUE(c.passed()) << name << " " << c.term << ": " << c.error << " > " << c.tolerance;
  }
}

TEST(Robots, RestingPuppySettlesAndStaysOnTheGround) {
  auto model = testing::load_shipped("puppy");
  ASSERT_TRUE(model);
  Simulator sim(model);
  const SettleResult rest = settle(sim, model->rest_positions());
  ASSERT_EQ(rest.status, StepStatus::kConverged);
  EXPECT_LT(rest.max_speed, 1e-3);
  const Trajectory tr = rollout(sim, rest.x, rest.x, Eigen::MatrixXd::Zero(60, model->num_motors()));
  ASSERT_TRUE(tr.ok()) << testing::describe(tr);
  const Eigen::Vector3d c0 = center_of_mass(*model, rest.x), c1 = center_of_mass(*model, tr.states.back());
  EXPECT_LT((c1 - c0).norm(), 1e-3) << "the resting Puppy drifted";
  // standing on its feet: lowest node near the ground, COM at about the rest height
  double ymin = 1e9;
  for (int i = 0; i < model->num_nodes(); ++i) ymin = std::min(ymin, tr.states.back()[3 * i + 1]);
  EXPECT_GT(ymin, -2e-3);
  EXPECT_LT(ymin, 1e-4);
  EXPECT_GT(c1.y(), 0.9 * center_of_mass(*model, model->rest_positions()).y() - 0.01);
}

// mean position of the centre leg's foot (nodes low on the leg between x = 6 and 8 cm)
Eigen::Vector3d tripod_foot(const Model& m, const Eigen::VectorXd& x) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i = 0; i < m.num_nodes(); ++i) {
    const auto X = m.mesh.nodes.row(i);
    if (X(0) > 0.06 - 1e-9 && X(0) < 0.08 + 1e-9 && X(1) < 0.005) {
      p += x.segment<3>(3 * i);
      ++n;
    }
  }
  return p / n;
}

// ramps the given contractions in over 20 steps, holds them 20 steps
Eigen::VectorXd actuate(Simulator& sim, const Eigen::VectorXd& rest, const Eigen::VectorXd& u) {
  const int ramp = 20, hold = 20;
  Eigen::MatrixXd U(ramp + hold, u.size());
  for (int k = 0; k < ramp + hold; ++k) U.row(k) = std::min(1.0, (k + 1.0) / ramp) * u.transpose();
  const Trajectory tr = rollout(sim, rest, rest, U);
  EXPECT_TRUE(tr.ok()) << testing::describe(tr);
  return tr.states.back();
}

// contracting one motor bends the centre leg towards its cable (body held, quasi-static)
TEST(Robots, TripodCentreLegBendsTowardsItsCable) {
  auto compiled = testing::load_shipped("tripod");
  ASSERT_TRUE(compiled);
  auto model = std::make_shared<Model>(*compiled);
  model->ground = false;
  const double torso_bottom = 0.06;  // the torso (y >= 6 cm) is held in place
  model->pinned.assign(model->num_dofs(), 0);
  for (int i = 0; i < model->num_nodes(); ++i)
    if (model->mesh.nodes(i, 1) >= torso_bottom - 1e-9)
      for (int d = 0; d < 3; ++d) model->pinned[3 * i + d] = 1;
  Simulator sim(model);
  const Eigen::VectorXd rest = model->rest_positions();
  auto foot_after = [&](double front, double back) {
    Eigen::VectorXd x = rest;
    const StepReport r = sim.solve_static(Eigen::Vector2d(front, back), x);
    EXPECT_EQ(r.status, StepStatus::kConverged);
    return tripod_foot(*model, x);
  };
  const Eigen::Vector3d foot0 = foot_after(0, 0);
  const double pull = 0.008;
  const Eigen::Vector3d front = foot_after(pull, 0), back = foot_after(0, pull), both = foot_after(pull, pull);
  std::printf("tripod foot, body held [mm]: front (%.2f, %.2f), back (%.2f, %.2f), both (%.2f, %.2f)\n",
              1e3 * (front - foot0).x(), 1e3 * (front - foot0).y(), 1e3 * (back - foot0).x(), 1e3 * (back - foot0).y(),
              1e3 * (both - foot0).x(), 1e3 * (both - foot0).y());
  EXPECT_GT(front.x() - foot0.x(), 2e-3);   // towards the front cable
  EXPECT_LT(back.x() - foot0.x(), -2e-3);   // towards the back cable
  EXPECT_GT(both.y() - foot0.y(), 2e-3);    // co-contraction shortens the leg
  EXPECT_LT(std::abs(both.x() - foot0.x()), 0.5 * std::abs(front.x() - foot0.x()));
}

// on the ground, co-contracting both motors lifts the centre foot off the ground
TEST(Robots, TripodCoContractionLiftsCentreFootOffTheGround) {
  auto model = testing::load_shipped("tripod");
  ASSERT_TRUE(model);
  Simulator sim(model);
  const SettleResult rest = settle(sim, model->rest_positions());
  ASSERT_EQ(rest.status, StepStatus::kConverged);
  auto lowest_foot_node = [&](const Eigen::VectorXd& x) {
    double y = 1e9;
    for (int i = 0; i < model->num_nodes(); ++i) {
      const auto X = model->mesh.nodes.row(i);
      if (X(0) > 0.06 - 1e-9 && X(0) < 0.08 + 1e-9 && X(1) < 0.005) y = std::min(y, x[3 * i + 1]);
    }
    return y;
  };
  EXPECT_LT(lowest_foot_node(rest.x), 0.0) << "the relaxed centre leg stands on the ground";
  const Eigen::VectorXd lifted = actuate(sim, rest.x, Eigen::Vector2d(0.028, 0.028));
  EXPECT_GT(lowest_foot_node(lifted), 1e-3) << "co-contracted, the centre foot clears the ground";
}

}  // namespace
}  // namespace sinew
