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
#include "job/codesign_task.hpp"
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
  // co-design: move the cable points jointly with the controls (job/codesign_task.hpp) instead
  // of optimizing the controls alone
  bool codesign = false;
  CodesignOptions codesign_options;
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
  // co-design runs: `model` is the design reached so far (its cable points moved), and
  bool codesign = false;
  std::vector<std::vector<Eigen::Vector3d>> design_cables;  // its cables' points at rest, per cable [m]
  // when finished or cancelled: the robot with the design found (cable points by position, motor
  // ranges refitted), to replace the design's cables and motor ranges with; and what changed
  std::shared_ptr<const RobotSpec> found_spec;
  std::vector<std::string> design_notes;
  double max_point_displacement = 0;     // [m] the farthest any cable point is from where it started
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
  void run_codesign(const OptimizationRequest& request);

  JobWorker<OptimizationSnapshot> worker_;
};

}  // namespace sinew
