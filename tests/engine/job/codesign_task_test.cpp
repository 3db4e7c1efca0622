// Co-design as the command line, the editor's job and sinew_bench run it (job/codesign_task.hpp):
// the same design and controls as a direct codesign() call, a result record that is the found
// design's own, a refusal in words without cables, and the job's snapshots showing the cables
// where the run has moved them, with the design found to accept at the end.
#include "job/codesign_task.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "job/optimization_job.hpp"
#include "model/compile.hpp"

namespace sinew {
namespace {

using Clock = std::chrono::steady_clock;

// the test box with its side cable; a given start, so no gait discovery runs
GaitSettings box_gait(int iterations) {
  GaitSettings g = testing::short_gait();
  g.name = "walk";
  g.iterations = iterations;
  g.initial_keyframes = {{"m0", {0.004, 0.008, 0.004, 0.0}}};
  return g;
}

OptimizeTaskRequest box_request(int iterations) {
  const testing::BoxRobot box = testing::make_box_robot();
  OptimizeTaskRequest r;
  r.spec = box.spec;
  r.mesh = std::make_shared<const TetMesh>(box.mesh);
  r.gait = box_gait(iterations);
  r.source = {"box.json", "box bytes"};
  return r;
}

std::vector<std::vector<Eigen::Vector3d>> rest_cables(const Model& m) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (int c = 0; c < static_cast<int>(m.cables.size()); ++c) out.push_back(cable_point_positions(m, c, m.rest_positions()));
  return out;
}

TEST(CodesignTask, IsADirectCodesignRunWithTheFoundDesignsRecord) {
  const OptimizeTaskRequest req = box_request(2);
  int heard = 0;
  CodesignTaskSink sink;
  sink.iteration = [&](const CodesignIteration& it) {
    EXPECT_EQ(it.iteration, heard++);
    ASSERT_TRUE(it.model);
    ASSERT_NE(it.trajectory, nullptr);
    EXPECT_TRUE(it.trajectory->ok());
    EXPECT_EQ(it.model->cables.size(), 1u);
    EXPECT_GT(it.z.size(), 0);
  };
  auto out = run_codesign_task(req, CodesignOptions{}, sink);
  ASSERT_TRUE(out.ok()) << out.error().message;
  const CodesignResult& cd = out->codesign;
  EXPECT_EQ(heard, static_cast<int>(cd.iterations.size()));
  ASSERT_GE(cd.iterations.size(), 2u);
  for (size_t i = 1; i < cd.iterations.size(); ++i) EXPECT_LE(cd.iterations[i].objective, cd.iterations[i - 1].objective);

  // the same as codesign() from the same start
  auto prepared = prepare_optimization(req.spec, req.mesh.get(), req.gait, std::nullopt);
  ASSERT_TRUE(prepared.ok()) << prepared.error().message;
  CodesignOptions o;
  o.max_iterations = 2;
  auto direct = codesign(req.spec, *req.mesh, req.gait, prepared->z0, o);
  ASSERT_TRUE(direct.ok()) << direct.error().message;
  ASSERT_EQ(direct->z.size(), cd.z.size());
  EXPECT_LT((direct->z - cd.z).norm(), 1e-12 * (1 + cd.z.norm()));
  EXPECT_DOUBLE_EQ(direct->objective.total, cd.objective.total);
  ASSERT_EQ(direct->found_design.size(), cd.found_design.size());
  for (size_t c = 0; c < cd.found_design.size(); ++c)
    for (size_t i = 0; i < cd.found_design[c].points.size(); ++i)
      EXPECT_LT((direct->found_design[c].points[i] - cd.found_design[c].points[i]).norm(), 1e-12);

  // the record is the found design's: its motion, its speed, every iteration, the source
  const ResultRecord& rec = out->record;
  EXPECT_EQ(rec.robot_hash, fnv1a_hex("box bytes"));
  ASSERT_EQ(rec.motor_names, std::vector<std::string>{"m0"});
  EXPECT_EQ(rec.iterations.size(), cd.iterations.size());
  EXPECT_DOUBLE_EQ(rec.objective, cd.objective.total);
  EXPECT_DOUBLE_EQ(rec.speed_body_lengths_per_min,
                   speed_body_lengths_per_minute(*cd.model, cd.trajectory, req.gait.timing, &req.gait.target));
  EXPECT_EQ(rec.com.size(), cd.trajectory.states.size());
  EXPECT_TRUE(out->result.sustained_failure.empty()) << out->result.sustained_failure;
  EXPECT_NE(rec.stop_reason.find("co-design"), std::string::npos) << rec.stop_reason;
  // the found robot file compiles and binds where the found model does
  auto found = testing::compile_or_die(cd.found_spec, *req.mesh);
  ASSERT_TRUE(found);
  const auto a = rest_cables(*found), b = rest_cables(*cd.model);
  ASSERT_EQ(a.size(), b.size());
  for (size_t c = 0; c < a.size(); ++c) {
    ASSERT_EQ(a[c].size(), b[c].size());
    for (size_t i = 0; i < a[c].size(); ++i) EXPECT_LT((a[c][i] - b[c][i]).norm(), 1e-9);
  }
}

TEST(CodesignTask, AgainstATargetDiscoveryCannotKeepUpWithItTracksThePace) {
  // from the default start: gait discovery runs, and the box is nowhere near 20 mm/s (30 BL/min)
  OptimizeTaskRequest req = box_request(2);
  req.gait.initial_keyframes.clear();
  req.gait.search_generations = 1;
  ASSERT_GT(req.gait.target.speed, 0.0);
  auto out = run_codesign_task(req, CodesignOptions{}, {});
  ASSERT_TRUE(out.ok()) << out.error().message;
  ASSERT_TRUE(out->result.discovery);
  const double found = out->result.discovery->speed * out->codesign.model->body_length / 60;
  ASSERT_LT(found, 0.75 * req.gait.target.speed) << "the premise: discovery walked slower than the target";
  EXPECT_TRUE(out->result.paced_by_discovery);
  // the objective reported is the gait's own (a fixed COM offset), not the paced one minimized
  const CodesignResult& cd = out->codesign;
  EXPECT_DOUBLE_EQ(out->record.objective, evaluate_objective(*cd.model, cd.trajectory, cd.targets, req.gait).total);
  GaitSettings paced = req.gait;
  paced.com_offset_free = true;
  EXPECT_NE(out->record.objective, evaluate_objective(*cd.model, cd.trajectory, cd.targets, paced).total);
  EXPECT_DOUBLE_EQ(cd.iterations.back().gait_objective, evaluate_objective(*cd.model, cd.trajectory, cd.targets, paced).total)
      << "the joint run minimized the paced objective";
}

TEST(CodesignTask, ARobotWithoutCablesIsRefusedInWords) {
  OptimizeTaskRequest req = box_request(1);
  req.spec.cables.clear();
  req.spec.motors.clear();
  auto out = run_codesign_task(req, CodesignOptions{}, {});
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(out.error().message.find("no cables"), std::string::npos) << out.error().message;
}

std::shared_ptr<const OptimizationSnapshot> wait_until(const OptimizationJob& job, auto done, double seconds = 300) {
  const auto t0 = Clock::now();
  auto s = job.snapshot();
  while (!done(*s) && std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    s = job.snapshot();
  }
  return s;
}

TEST(OptimizationJob, CodesignShowsTheCablesWhereTheRunHasMovedThemAndTheDesignFound) {
  OptimizationJob job;
  OptimizationRequest req;
  static_cast<OptimizeTaskRequest&>(req) = box_request(3);
  req.codesign = true;
  req.design_revision = 7;
  ASSERT_TRUE(job.start(req).ok());
  int running_with_cables = 0;
  auto s = wait_until(job, [&](const OptimizationSnapshot& s) {
    if (s.state == JobState::kRunning && !s.iterations.empty()) {
      // every iteration's snapshot: the cables of its own model, which its motion is of
      EXPECT_TRUE(s.codesign);
      EXPECT_FALSE(s.found_spec) << "the design found comes at the end";
      if (s.model && !s.design_cables.empty()) {
        ++running_with_cables;
        const auto rest = rest_cables(*s.model);
        EXPECT_EQ(rest.size(), s.design_cables.size());
        for (size_t c = 0; c < rest.size() && c < s.design_cables.size(); ++c)
          for (size_t i = 0; i < rest[c].size() && i < s.design_cables[c].size(); ++i)
            EXPECT_LT((rest[c][i] - s.design_cables[c][i]).norm(), 1e-12);
      }
      EXPECT_EQ(s.speeds.size(), s.iterations.size());
    }
    return s.finished();
  });
  ASSERT_EQ(s->state, JobState::kFinished) << s->message;
  EXPECT_GT(running_with_cables, 0);
  EXPECT_EQ(s->design_revision, 7u);
  EXPECT_TRUE(s->codesign);
  ASSERT_TRUE(s->result);
  ASSERT_TRUE(s->found_spec);
  ASSERT_TRUE(s->model);
  ASSERT_TRUE(s->best);
  EXPECT_EQ(s->controls.rows(), s->best->steps());
  EXPECT_NE(s->message.find("accept or discard"), std::string::npos) << s->message;
  // the robot to accept binds its points where the snapshot shows them
  ASSERT_EQ(s->found_spec->cables.size(), 1u);
  ASSERT_EQ(s->found_spec->cables[0].points.size(), s->design_cables[0].size());
  for (size_t i = 0; i < s->design_cables[0].size(); ++i) {
    const auto& p = s->found_spec->cables[0].points[i].position;
    ASSERT_TRUE(p.has_value());
    EXPECT_LT((Eigen::Vector3d((*p)[0], (*p)[1], (*p)[2]) - s->design_cables[0][i]).norm(), 1e-9);
  }
  // how far the points went is what the two designs say
  const auto start = rest_cables(*testing::compile_or_die(req.spec, *req.mesh));
  double far = 0;
  for (size_t i = 0; i < start[0].size(); ++i) far = std::max(far, (start[0][i] - s->design_cables[0][i]).norm());
  EXPECT_NEAR(s->max_point_displacement, far, 1e-12);
}

TEST(OptimizationJob, ACancelledCodesignKeepsTheBestDesignSoFar) {
  OptimizationJob job;
  OptimizationRequest req;
  static_cast<OptimizeTaskRequest&>(req) = box_request(200);
  req.codesign = true;
  req.codesign_options.relative_tolerance = -1;  // it runs until cancelled (or it finds no decrease)
  ASSERT_TRUE(job.start(req).ok());
  wait_until(job, [](const OptimizationSnapshot& s) { return s.iterations.size() >= 2 || s.finished(); });
  job.cancel();
  const auto t0 = Clock::now();
  auto s = wait_until(job, [](const OptimizationSnapshot& s) { return s.finished(); }, 60);
  std::printf("cancelled after %.3f s\n", std::chrono::duration<double>(Clock::now() - t0).count());
  ASSERT_EQ(s->state, JobState::kCancelled) << s->message;
  ASSERT_TRUE(s->found_spec) << "the design reached so far can still be accepted";
  ASSERT_TRUE(s->result);
  EXPECT_LT(s->iterations.size(), 200u);
}

}  // namespace
}  // namespace sinew
