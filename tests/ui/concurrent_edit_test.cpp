// Editing while optimizing, as the editor does it: the UI thread makes random
// design edits (and undoes them) while the optimization job runs on a copy,
// reads the published snapshots every "frame", and cancels and restarts the
// job. Run under ThreadSanitizer (-DSINEW_SANITIZE_THREAD=ON) this must give
// zero reports; everywhere, every cancel must land within a time step, and a
// snapshot must always name the revision it was started for.
#include <chrono>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "job/optimization_job.hpp"
#include "ui/document.hpp"

namespace sinew::ui {
namespace {

using Clock = std::chrono::steady_clock;

TEST(ConcurrentEdit, RandomEditsWhileTheJobRunsShareNothingAndCancelIsPrompt) {
  auto d = Document::open(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
  ASSERT_TRUE(d.ok()) << d.error().message;
  Document doc = std::move(*d);
  OptimizationJob job;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  double worst_cancel = 0;
  int runs = 0, snapshots = 0;
  for (int round = 0; round < 4; ++round) {
    OptimizationRequest req;
    req.spec = doc.spec();
    req.mesh = std::shared_ptr<const TetMesh>(doc.mesh(), &doc.mesh()->tets);
    req.gait = doc.gaits().at("walk");
    req.gait.timing = {6, 12, 4};
    req.gait.iterations = 20;
    req.design_revision = doc.revision();
    const auto started_for = doc.revision();
    ASSERT_TRUE(job.start(std::move(req)).ok());
    ++runs;
    // the UI thread's frames: edits and snapshot reads for a while
    const auto t0 = Clock::now();
    while (std::chrono::duration<double>(Clock::now() - t0).count() < 0.6 + 0.3 * round) {
      const double r = unit(rng);
      if (r < 0.3) doc.edit("Young's modulus", [&](RobotSpec& s) { s.material.youngs_modulus = 2e4 + 2e4 * unit(rng); });
      else if (r < 0.5) doc.edit("Friction", [&](RobotSpec& s) { s.ground.friction = 1000 * unit(rng); }, 0);
      else if (r < 0.6) doc.undo();
      else if (r < 0.7) doc.redo();
      else if (r < 0.8) {
        GaitSettings g = doc.gaits().at("walk");
        g.target.speed = 0.01 + 0.02 * unit(rng);
        ASSERT_TRUE(doc.set_gait(g, "Target path").ok());
      }
      auto s = job.snapshot();
      ++snapshots;
      EXPECT_EQ(s->design_revision, started_for);
      if (s->best) {
        EXPECT_EQ(s->best->states.size(), s->best->reports.size() + 1);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
    const std::string when = job.snapshot()->message;
    const auto tc = Clock::now();
    job.cancel();
    while (job.busy()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const double latency = std::chrono::duration<double>(Clock::now() - tc).count();
    worst_cancel = std::max(worst_cancel, latency);
    std::printf("cancel during '%s': %.1f ms\n", when.c_str(), latency * 1e3);
    const auto s = job.snapshot();
    EXPECT_TRUE(s->finished()) << to_string(s->state);
  }
  std::printf("%d runs, %d snapshot reads, worst cancel %.1f ms\n", runs, snapshots, worst_cancel * 1e3);
  // a cancel lands within one time step of the Tripod (about 10 ms here; slower under sanitizers)
  EXPECT_LT(worst_cancel, 1.0);
}

}  // namespace
}  // namespace sinew::ui
