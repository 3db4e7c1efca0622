#pragma once
// The editor's background optimization (MuJoCo simulate's pattern, STYLE.md 10):
// the UI thread posts a request holding its own copy of the design, a worker
// thread compiles, settles and optimizes it, and publishes immutable snapshots
// the UI reads whenever it draws. Nothing mutable is shared besides the
// snapshot pointer (under a mutex) and the cancel flag.
//
// A snapshot names the design revision it was computed for, so the UI never
// applies a result to a design it was not computed for.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "io/result_io.hpp"
#include "job/job_worker.hpp"
#include "job/optimize_task.hpp"
#include "job/result_record.hpp"
#include "mesh/mesh.hpp"
#include "opt/gait.hpp"
#include "opt/optimizer.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

// a run of job/optimize_task.hpp, with what the editor adds
struct OptimizationRequest : OptimizeTaskRequest {
  std::uint64_t design_revision = 0;     // the editor's edit counter when the request was made
  int nice_increment = 0;                // lower the worker's CPU priority (Linux nice) so a UI stays smooth
};

struct OptimizationSnapshot {
  JobState state = JobState::kIdle;
  std::string message;                   // what it is doing, or why it stopped / failed
  std::uint64_t design_revision = 0;
  std::uint64_t sequence = 0;            // increases with every publish
  std::shared_ptr<const Model> model;    // compiled design (with the gait's incline), once prepared
  std::vector<IterationReport> iterations;
  std::vector<double> speeds;            // body lengths per minute of the best motion after each iteration
  std::shared_ptr<const Trajectory> best;   // best motion so far
  Eigen::MatrixXd controls;              // K by #motors: u of the best motion
  std::vector<Eigen::Vector3d> targets;  // per step
  std::shared_ptr<const ResultRecord> result;  // when finished or cancelled after at least one rollout
  bool finished() const { return state == JobState::kFinished || state == JobState::kFailed || state == JobState::kCancelled; }
};

class OptimizationJob {
 public:
  OptimizationJob();
  ~OptimizationJob();  // cancels and joins
  OptimizationJob(const OptimizationJob&) = delete;
  OptimizationJob& operator=(const OptimizationJob&) = delete;

  // starts a run on the worker thread; an error if one is still running
  Status start(OptimizationRequest request);
  // asks the run to stop; returns at once (the worker stops within about one time step)
  void cancel();
  // cancels and waits for the worker to go idle
  void cancel_and_wait();
  bool busy() const;
  // the latest published snapshot (never null)
  std::shared_ptr<const OptimizationSnapshot> snapshot() const;

 private:
  void run(const OptimizationRequest& request);

  JobWorker<OptimizationSnapshot> worker_;
};

}  // namespace sinew
