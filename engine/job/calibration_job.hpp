#pragma once
// The editor's background calibration, on the jobs' machinery (job/job_worker.hpp): the UI thread posts a request holding its own copy
// of the design, the controls that were played and the tracking data; a worker
// thread (at a lower priority) runs calibrate() (calib/calibrate.hpp) and
// publishes an immutable snapshot after every Levenberg-Marquardt iteration: the
// objective and the fitted parameters so far, then the report. Nothing mutable
// is shared besides the snapshot pointer (under a mutex) and the cancel flag;
// the design is never changed here: applying a fit is the editor's, one undo step.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "calib/calibrate.hpp"
#include "calib/tracking.hpp"
#include "common/result.hpp"
#include "job/job_worker.hpp"
#include "mesh/mesh.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

struct CalibrationRequest {
  RobotSpec spec;                                  // the design, copied
  std::shared_ptr<const TetMesh> mesh;             // its body mesh
  Eigen::MatrixXd controls;                        // K by #motors: what was played, one row a step
  std::string controls_source;                     // where they came from (for messages)
  std::shared_ptr<const TrackingData> tracking;
  CalibrationOptions options;                      // what to fit; its cancel flag is the job's
  std::uint64_t design_revision = 0;               // the editor's edit counter when the request was made
  int nice_increment = 0;                          // lower the worker's CPU priority (Linux nice)
};

struct CalibrationSnapshot {
  JobState state = JobState::kIdle;
  std::string message;                             // what it is doing, or why it stopped / failed
  std::uint64_t design_revision = 0;
  std::uint64_t sequence = 0;                      // increases with every publish
  std::vector<ModelParameter> fit;                 // the fitted parameters, in the iterations' order
  std::vector<std::string> names;                  // their names (parameter_name)
  std::vector<CalibrationIteration> iterations;    // iteration 0: the start
  std::shared_ptr<const CalibrationReport> report; // when finished (or cancelled after an iteration)
  bool finished() const {
    return state == JobState::kFinished || state == JobState::kFailed || state == JobState::kCancelled;
  }
};

class CalibrationJob {
 public:
  CalibrationJob();
  ~CalibrationJob();  // cancels and joins
  CalibrationJob(const CalibrationJob&) = delete;
  CalibrationJob& operator=(const CalibrationJob&) = delete;

  // starts a run on the worker thread; an error if one is still running or the request is incomplete
  Status start(CalibrationRequest request);
  void cancel();           // returns at once; the worker stops within about one time step
  void cancel_and_wait();  // cancels and waits for the worker to go idle
  bool busy() const;
  std::shared_ptr<const CalibrationSnapshot> snapshot() const;  // never null

 private:
  void run(const CalibrationRequest& request);

  JobWorker<CalibrationSnapshot> worker_;
};

}  // namespace sinew
