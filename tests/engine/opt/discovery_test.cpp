// Gait discovery: deterministic for a seed whatever the number of threads, never worse
// than the default start it is given, its counts add up, and a cancel stops it.
#include "opt/discovery.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../test_robots.hpp"
#include "opt/optimizer.hpp"
#include "spec/motor_defaults.hpp"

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
  EXPECT_LE(one->score, one->default_score) << "the default start is one of the candidates";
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
  if (res->paced_by_discovery) {
    // discovery's best was far slower than the target: Gauss-Newton tracked the path's pace (its
    // history is on the free-offset objective), and the result walks at least as fast over
    // cycles 3-4 as discovery's candidate
    EXPECT_GE(res->speed_cycles_34, res->discovery_speed_cycles_34 - 1e-9);
    EXPECT_TRUE(std::isfinite(res->objective.total));
  } else {
    // Gauss-Newton starts from the discovered controls and only improves on them
    EXPECT_NEAR(res->iterations.front().objective, res->discovery->objective, 1e-6 * res->discovery->objective);
    EXPECT_LE(res->objective.total, res->discovery->objective);
  }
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

namespace sinew {
namespace {

// a design none of the shipped robots resembles: a 12 x 6 x 5 cm voxel slab on four legs,
// meshed by TetGen within 500 nodes (300), a cable down the front of each leg, a motor each, the
// editor's default gait (an asymmetric four-motor walk towards +x at 20 mm/s)
struct LeggedTable {
  RobotSpec spec;
  TetMesh mesh;
  LeggedTable() {
    VoxelShape v;
    v.nx = 12, v.ny = 5, v.nz = 6;
    v.cell = 0.01;
    v.filled.assign(v.nx * v.ny * v.nz, 0);
    for (int i = 0; i < v.nx; ++i)
      for (int k = 0; k < v.nz; ++k)
        for (int j = 3; j < 5; ++j) v.set(i, j, k);
    for (int i0 : {0, 10})
      for (int k0 : {0, 4})
        for (int i = i0; i < i0 + 2; ++i)
          for (int k = k0; k < k0 + 2; ++k)
            for (int j = 0; j < 3; ++j) v.set(i, j, k);
    TetrahedralizeOptions topt;
    topt.max_nodes = 500;  // 300 nodes, as sinew_bench --only designs meshes it
    auto tets = tetrahedralize(voxel_surface(v), topt);
    if (!tets) {
      ADD_FAILURE() << tets.error().message;
      return;
    }
    mesh = *tets;
    spec.name = "table";
    spec.body.tet_mesh_path = "inline";
    const RowMatrixX3i surface = boundary_triangles(mesh);
    for (int i0 : {0, 10})
      for (int k0 : {0, 4}) {
        const double x = (i0 + 2) * v.cell, z = (k0 + 1) * v.cell;
        CableSpec c;
        c.name = "leg" + std::to_string(spec.cables.size());
        for (double y : {0.029, 0.017, 0.004}) c.points.push_back(testing::bind(mesh, surface, {x, y, z}));
        spec.cables.push_back(c);
        MotorSpec m;
        m.name = "m" + std::to_string(spec.motors.size());
        m.cables = {static_cast<int>(spec.cables.size()) - 1};
        const ContractionBounds b = contraction_bounds_for_cable(0.025);  // the cable's length, as New motor does
        m.min_contraction = b.min;
        m.max_contraction = b.max;
        spec.motors.push_back(m);
      }
  }
};

// On a design nobody tuned, the plain objective ranks a lean or a lunge above walking:
// against a 20 mm/s target a body that never moves scores better than the seed that walks,
// because the walking seed's contractions also shift it back. Discovery's score (the COM
// term up to a constant offset, without the heading term) must pick a seed that keeps
// moving forward: over the last screened cycle as well as over both.
TEST(Discovery, OnAnUntunedLeggedDesignTheBestSeedWalksForward) {
  const LeggedTable t;
  ASSERT_GT(t.mesh.nodes.rows(), 0);
  auto model = testing::compile_or_die(t.spec, t.mesh);
  ASSERT_TRUE(model);
  GaitSettings gait;  // the editor's defaults
  auto problem = make_problem(model, gait);
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  const ControlParameterization param(*model, gait.timing, gait.symmetric);
  DiscoveryOptions opt;
  opt.generations = 0;  // the structured seeds only
  auto found = discover_gait(*problem, param, Eigen::VectorXd::Constant(param.num_parameters(), 0.002), opt);
  ASSERT_TRUE(found.ok()) << found.error().message;
  ASSERT_EQ(found->seeds.size(), 13u);
  const DiscoveryCandidate* best = nullptr;
  for (const DiscoveryCandidate& c : found->seeds)
    if (c.origin == found->best_origin) best = &c;
  ASSERT_NE(best, nullptr);
  std::printf("best seed: %s, %.2f BL/min (last cycle %.2f), score %.4g (default start %.4g), objective %.4g (%.4g)\n",
              best->origin.c_str(), best->speed, best->speed_last_cycle, best->score, found->default_score,
              best->objective, found->default_objective);
  EXPECT_NE(found->best_origin, "default start");
  // (0.25 and 0.26 BL/min on the mesh the simplifier makes since it keeps feet and length; 0.3+ before)
  EXPECT_GT(best->speed, 0.15) << "body lengths per minute over the two screened cycles";
  EXPECT_GT(best->speed_last_cycle, 0.15) << "and over the last one: it keeps walking, it did not lunge once";
  EXPECT_LE(found->score, found->default_score);
}

// never less than discovery found (issue 27): on the untuned legged design against a 20 mm/s
// target (far faster than it walks), Gauss-Newton tracks the pace discovery found and the
// result walks at least as fast over cycles 3-4 as discovery's candidate. (Seen with the
// editor's gait: discovery's candidate 0.26 BL/min, Gauss-Newton 0.82 without the floor and
// 0.94 with it, in 130 s; this is the short gait.)
TEST(Discovery, TheResultNeverWalksSlowerThanDiscoverysCandidate) {
  const LeggedTable t;
  ASSERT_GT(t.mesh.nodes.rows(), 0);
  auto model = testing::compile_or_die(t.spec, t.mesh);
  ASSERT_TRUE(model);
  GaitSettings gait = testing::short_gait();
  gait.iterations = 2;
  auto problem = make_problem(model, gait);
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  const ControlParameterization param(*model, gait.timing, gait.symmetric);
  OptimizerOptions opt;
  opt.max_iterations = gait.iterations;
  opt.discover = true;
  opt.discovery.generations = 0;
  auto kept = optimize(*problem, param, Eigen::VectorXd::Constant(param.num_parameters(), 0.002), opt);
  ASSERT_TRUE(kept.ok()) << kept.error().message;
  ASSERT_TRUE(kept->discovery);
  std::printf("discovery's candidate %.2f BL/min over cycles 3-4, the result %.2f (paced %d, kept discovery's %d)\n",
              kept->discovery_speed_cycles_34, kept->speed_cycles_34, kept->paced_by_discovery, kept->kept_discovery);
  EXPECT_TRUE(kept->paced_by_discovery) << "discovery walked far slower than the target";
  EXPECT_GE(kept->speed_cycles_34, kept->discovery_speed_cycles_34 - 1e-9);
  EXPECT_LT(kept->objective.total, std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace sinew
