#include "sweep/local_pool.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <deque>
#include <thread>

#include "sweep/process.hpp"

namespace sinew {

namespace {

// a status the pool writes itself; a folder that cannot be written to is reported, the sweep goes on
void record(const SweepFolder& folder, int index, const TaskStatus& s) {
  if (Status st = write_task_status(folder, index, s); !st)
    std::fprintf(stderr, "sweep: task %d: %s\n", index, st.error().message.c_str());
}

}  // namespace

std::vector<int> tasks_to_run(const SweepFolder& folder, bool retry_failed) {
  std::vector<int> out;
  for (int i = 0; i < folder.size(); ++i)
    if (task_needs_run(read_task_status(folder, i), retry_failed)) out.push_back(i);
  return out;
}

LocalSweepSummary run_sweep_locally(const SweepFolder& folder, const LocalSweepOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  int jobs = options.jobs;
  if (jobs <= 0) jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  LocalSweepSummary summary;
  summary.total = folder.size();
  std::vector<int> todo;
  for (int i : tasks_to_run(folder, options.retry_failed))
    if (std::find(options.exclude.begin(), options.exclude.end(), i) == options.exclude.end()) todo.push_back(i);
  summary.skipped = summary.total - static_cast<int>(todo.size());
  std::deque<int> pending(todo.begin(), todo.end());

  struct Running {
    pid_t pid;
    int index;
  };
  std::vector<Running> running;
  LocalSweepProgress progress;
  progress.total = summary.total;
  progress.to_run = static_cast<int>(todo.size());
  const auto report = [&](int finished_index, const TaskStatus& finished) {
    if (!options.on_progress) return;
    progress.running = static_cast<int>(running.size());
    progress.pending = static_cast<int>(pending.size());
    progress.elapsed_seconds = elapsed();
    const int finished_count = progress.done + progress.failed;
    if (finished_count > 0) {
      // the mean task time so far, spread over the processes
      const double mean = summary.task_seconds / finished_count;
      progress.eta_seconds = (progress.pending + 0.5 * progress.running) * mean / std::min(jobs, std::max(1, progress.pending + progress.running));
    }
    progress.finished_index = finished_index;
    progress.finished = finished;
    options.on_progress(progress);
  };

  const auto stop_requested = [&] { return options.stop && options.stop->load(); };
  bool stopping = false;
  while (!pending.empty() || !running.empty()) {
    if (!stopping && stop_requested()) {
      stopping = true;
      summary.stopped = true;
      pending.clear();
      for (const Running& r : running) kill(r.pid, SIGTERM);  // the supervisors pass it on and record "interrupted"
    }
    // start tasks up to `jobs`
    while (!stopping && !pending.empty() && static_cast<int>(running.size()) < jobs) {
      const int index = pending.front();
      pending.pop_front();
      auto pid = spawn_process({options.executable, "--headless", "sweep-task", folder.dir, "--index", std::to_string(index)}, "");
      if (!pid) {
        TaskStatus s;
        s.state = TaskState::kFailed;
        s.reason = "could not start the task's process: " + pid.error().message;
        s.host = host_name();
        s.started = s.finished = utc_now_iso();
        s.runner = "local";
        record(folder, index, s);
        ++progress.failed;
        ++summary.failed;
        report(index, s);
        continue;
      }
      running.push_back({*pid, index});
      report(-1, TaskStatus{});
    }
    // collect the ones that ended
    bool any = false;
    for (size_t k = 0; k < running.size();) {
      int wstatus = 0;
      const pid_t r = waitpid(running[k].pid, &wstatus, WNOHANG);
      if (r == 0 || (r < 0 && errno == EINTR)) {
        ++k;
        continue;
      }
      any = true;
      const int index = running[k].index;
      running.erase(running.begin() + static_cast<long>(k));
      TaskStatus s = read_task_status(folder, index);
      if (s.state == TaskState::kRunning || s.state == TaskState::kMissing) {
        // the supervisor itself ended without recording the task
        const ProcessExit e = r < 0 ? ProcessExit{} : decode_wait_status(wstatus);
        s.state = stopping ? TaskState::kInterrupted : TaskState::kFailed;
        s.reason = "sweep-task ended with " + describe(e) + " before recording the task";
        s.finished = utc_now_iso();
        s.pid = 0;
        record(folder, index, s);
      }
      summary.task_seconds += s.seconds;
      switch (s.state) {
        case TaskState::kDone: ++summary.done, ++progress.done; break;
        case TaskState::kInterrupted: ++summary.interrupted, ++progress.interrupted; break;
        default: ++summary.failed, ++progress.failed; break;
      }
      report(index, s);
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  summary.wall_seconds = elapsed();
  return summary;
}

}  // namespace sinew
