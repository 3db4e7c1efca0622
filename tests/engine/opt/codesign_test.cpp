// Co-design of cable points with the controls (opt/codesign.hpp): the regularizer's gradient
// against finite differences, and a short joint run on the Tripod with its points moved ~1 cm:
// the objective decreases, points stay on the surface and apart, the robot written compiles.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "mesh/surface_query.hpp"
#include "model/cable_design.hpp"
#include "opt/codesign.hpp"

namespace sinew {
namespace {

TEST(Codesign, RegularizerGradientMatchesFiniteDifferences) {
  auto tripod = testing::load_shipped("tripod");
  ASSERT_TRUE(tripod);
  const CableDesign design = cable_design(*tripod);
  CodesignOptions o;
  o.turning_weight = 0.3;
  o.min_spacing = 0.02;  // long enough that some segments are inside it
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2e-3, 2e-3);
  Eigen::VectorXd d(design.num_parameters());
  for (int i = 0; i < d.size(); ++i) d[i] = u(rng);
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  const double F = design_regularizer(design, d, o, &g, &H);
  EXPECT_GT(F, 0);
  double e2 = 0, r2 = 0;
  for (int i = 0; i < d.size(); ++i) {
    Eigen::VectorXd dp = d, dm = d;
    dp[i] += 1e-7;
    dm[i] -= 1e-7;
    const double fd = (design_regularizer(design, dp, o) - design_regularizer(design, dm, o)) / 2e-7;
    e2 += (g[i] - fd) * (g[i] - fd);
    r2 += fd * fd;
  }
  std::printf("regularizer gradient relative error %.3e\n", std::sqrt(e2 / r2));
  EXPECT_LT(std::sqrt(e2 / r2), 1e-6);
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
}

TEST(Codesign, TripodWithMovedPointsImprovesAndStaysOnTheSurface) {
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
  ASSERT_TRUE(spec.ok());
  auto mesh = load_body_mesh(*spec);
  ASSERT_TRUE(mesh.ok());
  auto model = testing::compile_or_die(*spec, *mesh);
  ASSERT_TRUE(model);
  const RobotSpec moved = perturb_cable_points(*spec, *model, 0.01, 1);
  const GaitSettings g = testing::short_gait();
  auto mm = testing::compile_or_die(moved, *mesh);
  ASSERT_TRUE(mm);
  const ControlParameterization param(*mm, g.timing, g.symmetric);
  Eigen::VectorXd z0 = Eigen::VectorXd::Constant(param.num_parameters(), 0.004);
  for (int p = 0; p < z0.size(); p += 2) z0[p] = 0.010;
  CodesignOptions o;
  o.max_iterations = 2;
  auto res = codesign(moved, *mesh, g, z0, o);
  ASSERT_TRUE(res.ok()) << res.error().message;
  ASSERT_GE(res->iterations.size(), 2u);
  for (const CodesignIteration& it : res->iterations)
    std::printf("iteration %d: F %.5e (gait %.5e, regularizer %.3e), largest move %.2f mm, %d rebound, %.2f s "
                "(sensitivities %.2f s)\n",
                it.iteration, it.objective, it.gait_objective, it.regularizer, it.max_point_move * 1e3, it.rebound,
                it.seconds, it.sensitivity_seconds);
  EXPECT_LT(res->iterations.back().objective, res->iterations.front().objective);
  for (size_t i = 1; i < res->iterations.size(); ++i)
    EXPECT_LE(res->iterations[i].objective, res->iterations[i - 1].objective);
  // the design found: on the surface, apart, recorded with the start, and it compiles
  ASSERT_EQ(res->found_design.size(), res->start_design.size());
  for (const CableDesignReport& c : res->found_design) {
    for (const Eigen::Vector3d& p : c.points)
      EXPECT_LT(closest_surface_point(mesh->nodes, boundary_triangles(*mesh), p).distance, 1e-9);
    EXPECT_GE(c.min_spacing, 0.9 * o.min_spacing) << c.name;
  }
  auto found = testing::compile_or_die(res->found_spec, *mesh);
  ASSERT_TRUE(found);
  for (const CablePoint& p : res->found_spec.cables[0].points) EXPECT_TRUE(p.position.has_value());
  auto reread = parse_robot_json(robot_to_json(res->found_spec));
  ASSERT_TRUE(reread.ok()) << reread.error().message;
  EXPECT_FALSE(res->notes.empty());
}

}  // namespace
}  // namespace sinew
