#pragma once
// A sweep on this machine: the tasks that still need to run, as child processes
// (`sinew --headless sweep-task DIR --index i`, each single-threaded), `jobs` at a time.
// A task that fails or crashes is recorded (by its supervisor, or here if the
// supervisor itself died) and the sweep goes on; a stop request ends the running
// tasks with SIGTERM (recorded as interrupted, so they run again next time).
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "sweep/sweep_folder.hpp"

namespace sinew {

struct LocalSweepProgress {
  int total = 0;       // tasks in the sweep
  int to_run = 0;      // tasks this run started with
  int done = 0, failed = 0, interrupted = 0, running = 0, pending = 0;  // of to_run
  double elapsed_seconds = 0;
  double eta_seconds = -1;  // -1 until a task has finished
  int finished_index = -1;  // the task that just finished (-1: a task started)
  TaskStatus finished;      // its status
};

struct LocalSweepOptions {
  int jobs = 0;                 // processes at once; 0: the number of cores
  bool retry_failed = false;    // run failed tasks again too
  std::vector<int> exclude;     // tasks not to run here (queued or running in Slurm)
  std::string executable;       // sinew
  std::function<void(const LocalSweepProgress&)> on_progress;
  const std::atomic<bool>* stop = nullptr;  // set to stop (e.g. from a SIGINT handler)
};

struct LocalSweepSummary {
  int total = 0, skipped = 0;   // skipped: already done (or failed, without retry_failed)
  int done = 0, failed = 0, interrupted = 0;  // of the tasks run now
  double wall_seconds = 0;      // this run
  double task_seconds = 0;      // the sum of the tasks' own times (this run)
  bool stopped = false;
};

// the indices of the tasks still to run, in order
std::vector<int> tasks_to_run(const SweepFolder& folder, bool retry_failed);

LocalSweepSummary run_sweep_locally(const SweepFolder& folder, const LocalSweepOptions& options);

}  // namespace sinew
