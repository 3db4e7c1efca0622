// The jobs' shared machinery (job/job_worker.hpp): one run at a time, snapshots in order,
// a throwing body ends the run as failed with the reason, cancel reaches the body.
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "job/job_worker.hpp"

namespace sinew {
namespace {

struct Snap {
  JobState state = JobState::kIdle;
  std::string message;
  std::uint64_t sequence = 0;
  int value = 0;
};

// waits for the worker to go idle, failing when it does not within a long time
void wait_idle(const JobWorker<Snap>& w) {
  for (int i = 0; i < 60000 && w.busy(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_FALSE(w.busy());
}

TEST(JobWorker, RunsTheBodyAndPublishesInOrder) {
  JobWorker<Snap> w;
  auto first = std::make_shared<Snap>();
  first->state = JobState::kPreparing;
  ASSERT_TRUE(w.start(first, 0, [&] {
    auto s = std::make_shared<Snap>(*w.snapshot());
    s->state = JobState::kFinished;
    s->value = 7;
    w.publish(s);
  }, "a test job", "nothing changed"));
  wait_idle(w);
  EXPECT_EQ(w.snapshot()->state, JobState::kFinished);
  EXPECT_EQ(w.snapshot()->value, 7);
  EXPECT_EQ(w.snapshot()->sequence, 2u);
}

TEST(JobWorker, AThrowingBodyFailsTheRunWithTheReason) {
  JobWorker<Snap> w;
  ASSERT_TRUE(w.start(std::make_shared<Snap>(), 0, [] { throw std::runtime_error("out of memory"); }, "a test job",
                      "the design is unchanged"));
  wait_idle(w);
  EXPECT_EQ(w.snapshot()->state, JobState::kFailed);
  EXPECT_EQ(w.snapshot()->message, "failed: out of memory; the design is unchanged");
  // and the next run starts
  EXPECT_TRUE(w.start(std::make_shared<Snap>(), 0, [] {}, "a test job", ""));
  wait_idle(w);
}

TEST(JobWorker, OneRunAtATimeAndCancelReachesTheBody) {
  JobWorker<Snap> w;
  std::atomic<bool> saw_cancel{false};
  ASSERT_TRUE(w.start(std::make_shared<Snap>(), 5, [&] {
    while (!w.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    saw_cancel = true;
  }, "a test job", ""));
  const Status again = w.start(std::make_shared<Snap>(), 0, [] {}, "a test job", "");
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().message, "a test job is already running: cancel it first");
  w.cancel_and_wait();
  EXPECT_TRUE(saw_cancel);
  EXPECT_FALSE(w.busy());
}

// a body that has published its final snapshot may still be freeing what it built: a start
// right after the caller saw "finished" waits for it rather than calling it still running
TEST(JobWorker, AStartAfterTheFinalSnapshotWaitsForTheThreadToEnd) {
  JobWorker<Snap> w;
  std::atomic<bool> published{false};
  ASSERT_TRUE(w.start(std::make_shared<Snap>(), 0, [&] {
    auto s = std::make_shared<Snap>(*w.snapshot());
    s->state = JobState::kFinished;
    w.publish(s);
    published = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // tearing down
  }, "a test job", ""));
  while (!published) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(w.busy());
  const Status again = w.start(std::make_shared<Snap>(), 0, [] {}, "a test job", "");
  EXPECT_TRUE(again.ok()) << again.error().message;
  wait_idle(w);
}

}  // namespace
}  // namespace sinew
