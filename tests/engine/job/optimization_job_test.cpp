// The background optimization job: snapshots published per iteration and tied
// to the design revision they were computed for, cancellation that lands within
// a time step, results equal to a direct run, and errors as a failed state.
#include "job/optimization_job.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "diff/sensitivity.hpp"
#include "sim/cholesky.hpp"

namespace sinew {
namespace {

using Clock = std::chrono::steady_clock;

GaitSettings short_gait(int iterations) {
  GaitSettings g = testing::short_gait();
  g.iterations = iterations;
  // a given start (the default value), so these tests time the job, not gait discovery
  g.initial_keyframes = {{"front", {0.002, 0.002, 0.002, 0.002}}, {"back", {0.002, 0.002, 0.002, 0.002}}};
  return g;
}

OptimizationRequest tripod_request(int iterations, std::uint64_t revision) {
  OptimizationRequest r;
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
  EXPECT_TRUE(spec.ok()) << spec.error().message;
  r.spec = *spec;
  r.gait = short_gait(iterations);
  r.design_revision = revision;
  r.source = {"robots/tripod.json", "tripod bytes"};
  return r;
}

std::shared_ptr<const OptimizationSnapshot> wait_until(const OptimizationJob& job, auto done, double seconds = 300) {
  const auto t0 = Clock::now();
  auto s = job.snapshot();
  while (!done(*s) && std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    s = job.snapshot();
  }
  return s;
}

TEST(OptimizationJob, PublishesIterationsAndAResultForItsRevision) {
  OptimizationJob job;
  EXPECT_EQ(job.snapshot()->state, JobState::kIdle);
  ASSERT_TRUE(job.start(tripod_request(2, 41)).ok());
  EXPECT_FALSE(job.start(tripod_request(2, 42)).ok()) << "a second run while one is busy must be refused";
  std::uint64_t last_sequence = 0;
  size_t seen_iterations = 0;
  auto s = wait_until(job, [&](const OptimizationSnapshot& s) {
    EXPECT_GE(s.sequence, last_sequence);
    last_sequence = s.sequence;
    seen_iterations = std::max(seen_iterations, s.iterations.size());
    return s.finished();
  });
  ASSERT_EQ(s->state, JobState::kFinished) << s->message;
  EXPECT_EQ(s->design_revision, 41u);
  ASSERT_TRUE(s->result);
  EXPECT_EQ(s->result->robot_path, "robots/tripod.json");
  EXPECT_EQ(s->result->robot_hash, fnv1a_hex("tripod bytes"));
  EXPECT_GE(s->iterations.size(), 2u);
  EXPECT_EQ(s->speeds.size(), s->iterations.size());
  ASSERT_TRUE(s->best);
  EXPECT_TRUE(s->best->ok());
  EXPECT_EQ(s->controls.rows(), s->best->steps());
  // the result is the same as a direct, synchronous run of the same problem
  auto req = tripod_request(2, 0);
  auto prepared = prepare_optimization(req.spec, nullptr, req.gait, std::nullopt);
  ASSERT_TRUE(prepared.ok());
  OptimizerOptions opt;
  opt.max_iterations = 2;
  auto direct = optimize(prepared->problem, *prepared->param, prepared->z0, opt);
  ASSERT_TRUE(direct.ok());
  EXPECT_NEAR(direct->objective.total, s->result->objective, 1e-9 * std::abs(direct->objective.total));
  EXPECT_FALSE(job.busy());
}

TEST(OptimizationJob, CancelStopsMidIterationAndKeepsTheBest) {
  OptimizationJob job;
  ASSERT_TRUE(job.start(tripod_request(50, 7)).ok());
  // wait for the initial rollout, then cancel in the middle of the next iteration
  auto s = wait_until(job, [](const OptimizationSnapshot& s) { return !s.iterations.empty() || s.finished(); });
  ASSERT_FALSE(s->iterations.empty()) << s->message;
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  const auto t0 = Clock::now();
  job.cancel();
  s = wait_until(job, [](const OptimizationSnapshot& s) { return s.finished(); }, 30);
  const double latency = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(s->state, JobState::kCancelled) << s->message;
  ASSERT_TRUE(s->result) << "a cancelled run keeps its best result";
  EXPECT_LE(s->result->objective, s->iterations.front().objective);
  // one rollout of this short gait takes far longer than the worker needs to notice:
  // a cancel that waited for the iteration to end would take seconds
  EXPECT_LT(latency, 1.0) << "cancel took " << latency << " s";
  std::printf("cancel latency %.1f ms\n", latency * 1e3);
  // and the job can run again
  ASSERT_TRUE(job.start(tripod_request(0, 8)).ok());
  s = wait_until(job, [](const OptimizationSnapshot& s) { return s.finished(); });
  EXPECT_EQ(s->state, JobState::kFinished) << s->message;
  EXPECT_EQ(s->design_revision, 8u);
}

// a sharp turn runs directly, then as a continuation in stages (OptimizerOptions::turn_per_stage_deg):
// the status names the run under way, and the history the snapshot ends on is the kept run's,
// the result's iterations, not whichever run came last
OptimizationRequest sharp_turn_request(std::uint64_t revision) {
  OptimizationRequest r = tripod_request(1, revision);
  r.gait.target.kind = TargetPath::Kind::kArc;  // a right arc sweeping 60 degrees: two stages of 30
  r.gait.target.radius = r.gait.target.speed * 2 * r.gait.timing.cycle_steps * r.spec.simulation.time_step / (M_PI / 3);
  return r;
}

TEST(OptimizationJob, AContinuationEndsOnTheKeptRunsHistory) {
  OptimizationJob job;
  // cancelled during the continuation: the direct run's result and its history
  ASSERT_TRUE(job.start(sharp_turn_request(5)).ok());
  bool saw_direct = false;
  auto s = wait_until(job, [&](const OptimizationSnapshot& s) {
    saw_direct |= s.message.find("direct run (then 2 continuation stages") != std::string::npos;
    return s.message.find("continuation stage 1 of 2") != std::string::npos || s.finished();
  });
  EXPECT_TRUE(saw_direct);
  ASSERT_FALSE(s->finished()) << s->message;
  ASSERT_FALSE(s->iterations.empty());
  EXPECT_EQ(s->iterations.front().stage, 1) << "the snapshot shows the run under way";
  job.cancel();
  s = wait_until(job, [](const OptimizationSnapshot& s) { return s.finished(); }, 60);
  ASSERT_EQ(s->state, JobState::kCancelled) << s->message;
  ASSERT_TRUE(s->result);
  ASSERT_TRUE(s->result->continuation.has_value());
  EXPECT_FALSE(s->result->continuation->kept);
  ASSERT_FALSE(s->iterations.empty());
  EXPECT_EQ(s->iterations.size(), s->result->iterations.size());
  EXPECT_EQ(s->speeds.size(), s->iterations.size());
  for (size_t i = 0; i < s->iterations.size(); ++i) {
    EXPECT_EQ(s->iterations[i].stage, 0) << "iteration " << i;
    EXPECT_DOUBLE_EQ(s->iterations[i].objective, s->result->iterations[i].objective) << "iteration " << i;
  }
  EXPECT_NE(s->message.find("the direct run's result kept"), std::string::npos) << s->message;

  // run to the end: the kept run's history, whichever it is
  ASSERT_TRUE(job.start(sharp_turn_request(6)).ok());
  s = wait_until(job, [](const OptimizationSnapshot& s) { return s.finished(); });
  ASSERT_EQ(s->state, JobState::kFinished) << s->message;
  ASSERT_TRUE(s->result && s->result->continuation.has_value());
  const ContinuationReport& c = *s->result->continuation;
  ASSERT_EQ(c.stages.size(), 2u);
  const int kept = c.kept ? 2 : 0;
  ASSERT_EQ(s->iterations.size(), s->result->iterations.size());
  for (size_t i = 0; i < s->iterations.size(); ++i) {
    EXPECT_EQ(s->iterations[i].stage, kept) << "iteration " << i;
    EXPECT_DOUBLE_EQ(s->iterations[i].objective, s->result->iterations[i].objective) << "iteration " << i;
  }
  EXPECT_NE(s->message.find(c.kept ? "the continuation's result kept" : "the direct run's result kept"), std::string::npos)
      << s->message;
  std::printf("kept: %s; %s\n", c.kept ? "continuation" : "direct run", s->message.c_str());
}

TEST(OptimizationJob, InvalidDesignEndsInAFailedStateWithTheReason) {
  OptimizationJob job;
  auto req = tripod_request(2, 3);
  req.spec.material.poisson_ratio = 0.7;  // not a material
  ASSERT_TRUE(job.start(std::move(req)).ok());
  auto s = wait_until(job, [](const OptimizationSnapshot& s) { return s.finished(); });
  EXPECT_EQ(s->state, JobState::kFailed);
  EXPECT_NE(s->message.find("oisson"), std::string::npos) << s->message;
}

// a design meshed in the editor and never saved names no mesh file: the job is given
// the mesh it is shown, and optimizes it (it once failed with "got neither")
TEST(OptimizationJob, AnUnsavedDesignWithItsMeshInMemoryOptimizes) {
  auto req = tripod_request(1, 5);
  auto tets = load_body_mesh(req.spec);
  ASSERT_TRUE(tets.ok()) << tets.error().message;
  req.spec.body.tet_mesh_path.clear();
  req.spec.body.surface_mesh_path.clear();
  req.spec.base_dir.clear();
  req.mesh = std::make_shared<const TetMesh>(*tets);
  req.source = {"", "unsaved tripod bytes"};
  OptimizationJob job;
  ASSERT_TRUE(job.start(std::move(req)).ok());
  auto s = wait_until(job, [](const OptimizationSnapshot& s) { return s.finished(); });
  ASSERT_EQ(s->state, JobState::kFinished) << s->message;
  ASSERT_TRUE(s->result);
  EXPECT_EQ(s->result->robot_path, "");
  // without the mesh the same spec is refused with the reason, not a crash
  auto bare = tripod_request(1, 6);
  bare.spec.body.tet_mesh_path.clear();
  ASSERT_TRUE(job.start(std::move(bare)).ok());
  s = wait_until(job, [](const OptimizationSnapshot& s) { return s.finished(); });
  EXPECT_EQ(s->state, JobState::kFailed);
  EXPECT_NE(s->message.find("tet_mesh"), std::string::npos) << s->message;
}

TEST(OptimizationJob, DestroyingARunningJobCancelsIt) {
  const auto t0 = Clock::now();
  {
    OptimizationJob job;
    ASSERT_TRUE(job.start(tripod_request(50, 1)).ok());
    wait_until(job, [](const OptimizationSnapshot& s) { return s.state == JobState::kRunning || s.finished(); });
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 60.0);
}

// a CHOLMOD allocation failure on the worker (injected) fails the run with its reason;
// the process lives on, and the next run works
TEST(OptimizationJob, AllocationFailureOnTheWorkerIsAnError) {
  OptimizationJob job;
  inject_cholmod_failure_for_testing(40);  // during the settle or the first rollout
  ASSERT_TRUE(job.start(tripod_request(2, 3)).ok());
  auto s = wait_until(job, [](const OptimizationSnapshot& s) { return s.finished(); });
  inject_cholmod_failure_for_testing(0);
  EXPECT_EQ(s->state, JobState::kFailed);
  EXPECT_NE(s->message.find("CHOLMOD"), std::string::npos) << s->message;
  EXPECT_NE(s->message.find("design is unchanged"), std::string::npos) << s->message;
  EXPECT_FALSE(job.busy());
  ASSERT_TRUE(job.start(tripod_request(1, 4)).ok());
  s = wait_until(job, [](const OptimizationSnapshot& s) { return s.finished(); });
  EXPECT_EQ(s->state, JobState::kFinished) << s->message;
}

// the same failure inside the sensitivity workers is the pass's error, not a dead process
TEST(OptimizationJob, AllocationFailureInSensitivityWorkersIsAnError) {
  auto req = tripod_request(1, 0);
  auto prepared = prepare_optimization(req.spec, nullptr, req.gait, std::nullopt);
  ASSERT_TRUE(prepared.ok()) << prepared.error().message;
  Simulator sim(prepared->model);
  const Trajectory tr = rollout(sim, prepared->problem.rest_state, prepared->problem.rest_state,
                                prepared->param->controls(prepared->z0));
  ASSERT_TRUE(tr.ok());
  inject_cholmod_failure_for_testing(5);
  SensitivityOptions so;
  so.threads = 2;
  auto jac = trajectory_sensitivities(prepared->model, tr, *prepared->param, so);
  inject_cholmod_failure_for_testing(0);
  ASSERT_FALSE(jac.ok());
  EXPECT_NE(jac.error().message.find("CHOLMOD"), std::string::npos) << jac.error().message;
}

}  // namespace
}  // namespace sinew
