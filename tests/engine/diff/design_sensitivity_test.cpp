// Cable attachment points as design parameters (model/cable_design.hpp) and their derivatives
// (diff/design_sensitivity.hpp): the parameterization itself, the mixed derivative of the cable
// energy's gradient and the direct dGamma/dd against central differences, the turning
// regularizer's gradient, and whole-trajectory dx_k/dd (through the settling) on the Tripod
// against central differences of whole rollouts.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "diff/design_check.hpp"
#include "diff/design_sensitivity.hpp"
#include "energy/cable.hpp"
#include "mesh/surface_query.hpp"
#include "model/cable_design.hpp"

namespace sinew {
namespace {

using testing::load_shipped;
using testing::make_box_robot;

TEST(CableDesign, ZeroOffsetIsTheModelAndOffsetsMoveInTheTrianglePlane) {
  auto r = make_box_robot();
  auto model = testing::compile_or_die(r.spec, r.mesh);
  ASSERT_TRUE(model);
  const CableDesign design = cable_design(*model);
  ASSERT_EQ(design.num_parameters(), 2 * static_cast<int>(model->cables[0].point_nodes.size()));
  const Eigen::VectorXd X = model->rest_positions();
  auto same = apply_cable_design(*model, design, Eigen::VectorXd::Zero(design.num_parameters()));
  EXPECT_NEAR(same->cables[0].assembly_length, model->cables[0].assembly_length, 1e-15);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(design.num_parameters());
  d[0] = 1e-3;
  d[3] = -2e-3;
  auto moved = apply_cable_design(*model, design, d);
  const auto p = cable_point_positions(*moved, 0, X);
  const auto q = design_point_positions(design, 0, d);
  for (size_t j = 0; j < p.size(); ++j) {
    EXPECT_LT((p[j] - q[j]).norm(), 1e-14);
    EXPECT_NEAR(moved->cables[0].point_weights[j].sum(), 1.0, 1e-14);
    const CablePointFrame& f = design.points[j];
    EXPECT_NEAR(f.e1.norm(), 1, 1e-14);
    EXPECT_NEAR(f.e1.dot(f.e2), 0, 1e-14);
  }
  EXPECT_NEAR((q[0] - design.points[0].base).norm(), 1e-3, 1e-15);
  EXPECT_NEAR(moved->cables[0].assembly_length, cable_length(*moved, 0, X), 1e-15);
}

TEST(CableDesign, MixedDerivativeOfTheCableGradientMatchesFiniteDifferences) {
  auto r = make_box_robot();
  auto box = testing::compile_or_die(r.spec, r.mesh);
  auto tripod = load_shipped("tripod");
  ASSERT_TRUE(box && tripod);
  for (const auto& m : {box, tripod})
    for (ControlMode mode : {ControlMode::kContraction, ControlMode::kTension})
      for (unsigned seed : {1u, 2u}) {
        DesignEnergyCheckOptions o;
        o.seed = seed;
        o.mode = mode;
        const DesignEnergyCheck c = check_design_energy_derivatives(*m, o);
        std::printf("%s %s seed %u: d(grad E)/dd error %.3e, dGamma/dd error %.3e over %d columns\n", m->name.c_str(),
                    mode == ControlMode::kContraction ? "contraction" : "tension", seed, c.gradient_error,
                    c.gamma_error, c.columns);
        EXPECT_GT(c.columns, 0);
        EXPECT_LT(c.gradient_error, 1e-6);
        EXPECT_LT(c.gamma_error, 1e-7);
      }
}

TEST(CableDesign, TurningIsTheSumOfAnglesAndItsGradientMatchesFiniteDifferences) {
  std::vector<Eigen::Vector3d> p{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {2, 1, 0.5}};
  const double expected = M_PI / 2 + std::acos(Eigen::Vector3d(1, 0, 0.5).normalized().dot(Eigen::Vector3d(0, 1, 0)));
  std::vector<Eigen::Vector3d> g;
  EXPECT_NEAR(cable_turning(p, &g), expected, 1e-6);
  const double h = 1e-6;
  for (size_t j = 0; j < p.size(); ++j)
    for (int a = 0; a < 3; ++a) {
      auto pp = p, pm = p;
      pp[j][a] += h;
      pm[j][a] -= h;
      EXPECT_NEAR(g[j][a], (cable_turning(pp) - cable_turning(pm)) / (2 * h), 1e-7);
    }
  // straight: no turning, and still differentiable (smoothed at zero)
  std::vector<Eigen::Vector3d> s{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_LT(cable_turning(s, &g), 2e-3);
  EXPECT_TRUE(g[1].allFinite());
  EXPECT_NEAR(cable_min_spacing(p), 1.0, 1e-15);
}

TEST(CableDesign, ABoundDesignIsOnTheSurfaceAndCrossesEdges) {
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
  ASSERT_TRUE(spec.ok());
  auto mesh = load_body_mesh(*spec);
  ASSERT_TRUE(mesh.ok());
  auto model = testing::compile_or_die(*spec, *mesh);
  ASSERT_TRUE(model);
  const CableDesign design = cable_design(*model);
  // at zero offset: the same points
  const RobotSpec same = cable_design_spec(*spec, *model, design, Eigen::VectorXd::Zero(design.num_parameters()), true);
  auto again = testing::compile_or_die(same, *mesh);
  ASSERT_TRUE(again);
  const Eigen::VectorXd X = model->rest_positions();
  for (size_t c = 0; c < model->cables.size(); ++c) {
    const auto a = cable_point_positions(*model, static_cast<int>(c), X), b = cable_point_positions(*again, static_cast<int>(c), X);
    ASSERT_EQ(a.size(), b.size());
    for (size_t j = 0; j < a.size(); ++j) EXPECT_LT((a[j] - b[j]).norm(), 1e-12);
  }
  // 1 cm along the surface: every point leaves its triangle, binds to another, on the surface
  Eigen::VectorXd d = Eigen::VectorXd::Zero(design.num_parameters());
  for (int i = 0; i < design.num_parameters(); i += 2) d[i] = 1e-2;
  const RobotSpec moved = cable_design_spec(*spec, *model, design, d, false);
  int rebound = 0;
  for (size_t c = 0; c < moved.cables.size(); ++c)
    for (size_t j = 0; j < moved.cables[c].points.size(); ++j) {
      const CablePoint& cp = moved.cables[c].points[j];
      const Eigen::Vector3d at = surface_point_position(model->surface, cp.triangle, cp.barycentric, X);
      EXPECT_LT(closest_surface_point(model->mesh.nodes, model->surface, at).distance, 1e-12);
      if (cp.triangle != spec->cables[c].points[j].triangle) ++rebound;
    }
  EXPECT_GT(rebound, 0);
}

// the worst bug this project can have: a wrong derivative. dx_k/dd of whole Tripod rollouts
// (the settling included) against central differences
TEST(DesignSensitivity, TripodTrajectoryDerivativesMatchRollouts) {
  auto tripod = load_shipped("tripod");
  ASSERT_TRUE(tripod);
  DesignTrajectoryCheckOptions o;
  o.timing = testing::short_gait().timing;
  o.max_columns = 3;
  auto checks = check_design_trajectory_sensitivities(tripod, o);
  ASSERT_TRUE(checks.ok()) << checks.error().message;
  ASSERT_EQ(checks->size(), 4u);
  for (const DesignTrajectoryCheck& c : *checks) {
    std::printf("design column %d: dx/dd error %.3e, dCOM/dd %.3e, dGamma/dd %.3e\n", c.column, c.state_error,
                c.com_error, c.gamma_error);
    EXPECT_LT(c.state_error, 1e-4);
    EXPECT_LT(c.com_error, 1e-4);
    EXPECT_LT(c.gamma_error, 1e-4);
  }
}

}  // namespace
}  // namespace sinew
