#pragma once
// One task of a sweep. `sinew --headless sweep-task DIR --index i` supervises: it
// records the task as running, starts a worker process (the same command with
// --worker) with its output in the task's log, and when the worker ends records
// done, failed with the reason (the worker's error, or how it died: a crash is a
// signal), or interrupted (SIGINT / SIGTERM: Ctrl-C, a local sweep stopped, Slurm's
// time limit or scancel). Only the supervisor writes status.json, so a worker that
// crashes still leaves its reason; Slurm and the local pool both run the supervisor.
#include <csignal>
#include <string>

#include "common/result.hpp"
#include "sweep/sweep_folder.hpp"

namespace sinew {

// the worker: runs task `index` in this process, single-threaded, the same computation as
// `sinew --headless optimize` (or `simulate`): optimize writes result.json (a sinew-result)
// and result.csv; simulate writes trajectory.json and result.json (a summary). Progress
// goes to stdout
Status run_sweep_task(const SweepFolder& folder, int index);

// the file a failing worker leaves its reason in, for the supervisor
std::string task_error_file(const SweepFolder& folder, int index);

struct SuperviseOptions {
  std::string executable;     // sinew (the worker is `executable --headless sweep-task DIR --index i --worker`)
  std::string runner = "local";  // recorded in the status: "local", "slurm JOB_INDEX"
};

// runs the task's worker and records how it went; the returned status is the one written.
// SIGINT and SIGTERM received meanwhile are passed to the worker and make the task interrupted
TaskStatus supervise_sweep_task(const SweepFolder& folder, int index, const SuperviseOptions& options);

}  // namespace sinew
