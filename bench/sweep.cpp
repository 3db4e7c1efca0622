// sinew_bench --only sweep: sweeps through the sinew binary.
//   1) a 16-task Tripod sweep (4 Young's moduli x 4 target speeds; gait discovery's 13
//      structured seeds, then 2 Gauss-Newton iterations) as local processes, 2 at a time:
//      wall time against the sum of the tasks' own times (the speedup of the pool)
//   2) the overhead Slurm adds per task: 16 short tasks (a 10-step Tripod simulation) as a
//      job array on the one-node Slurm of scripts/slurm_local.sh (needs root), against the
//      same tasks as local processes; (Slurm wall - local wall) x CPUs / tasks
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "common/atomic_file.hpp"
#include "measure.hpp"
#include "sweep/process.hpp"
#include "sweep/sweep_folder.hpp"

namespace sinew::bench {
namespace {

namespace fs = std::filesystem;

struct SweepRun {
  bool ok = false;
  double wall = 0;        // start to the last result
  double task_sum = 0;    // the tasks' own times (status.json "seconds")
  int done = 0;
  std::string note;
};

// the tasks' own times once every task of the folder is done
bool read_tasks(const std::string& dir, SweepRun& r) {
  auto folder = open_sweep_folder(dir);
  if (!folder) {
    r.note = folder.error().message;
    return false;
  }
  r.done = 0;
  r.task_sum = 0;
  for (int i = 0; i < folder->size(); ++i) {
    const TaskStatus s = read_task_status(*folder, i);
    if (s.state == TaskState::kDone) ++r.done, r.task_sum += s.seconds;
  }
  return r.done == folder->size();
}

SweepRun run_local(const std::string& sinew, const std::string& sweep, const std::string& dir, int jobs) {
  SweepRun r;
  const auto t0 = Clock::now();
  auto out = run_command({sinew, "--headless", "sweep", sweep, "--out", dir, "--jobs", std::to_string(jobs)});
  r.wall = seconds_since(t0);
  if (!out || !out->exit.succeeded()) {
    r.note = out ? describe(out->exit) + ": " + out->err : out.error().message;
    return r;
  }
  r.ok = read_tasks(dir, r);
  return r;
}

SweepRun run_slurm(const std::string& sinew, const std::string& sweep, const std::string& dir) {
  SweepRun r;
  const auto t0 = Clock::now();
  auto out = run_command({sinew, "--headless", "sweep", sweep, "--out", dir, "--slurm", "--submit"});
  if (!out || !out->exit.succeeded()) {
    r.note = out ? describe(out->exit) + ": " + out->err + out->out : out.error().message;
    return r;
  }
  while (seconds_since(t0) < 600) {
    if (read_tasks(dir, r)) {
      r.wall = seconds_since(t0);
      r.ok = true;
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  r.note = "the job array did not finish in 600 s";
  return r;
}

}  // namespace

bool run_sweep_bench(const std::string& robots_dir, const std::string& sinew, bool quick) {
  std::printf("\nsweeps (sinew: %s)\n", sinew.c_str());
  if (sinew.empty() || access(sinew.c_str(), X_OK) != 0) {
    std::printf("  no sinew binary: give --sinew PATH\n");
    return false;
  }
  const fs::path work = fs::temp_directory_path() / ("sinew_bench_sweep_" + std::to_string(getpid()));
  fs::create_directories(work);
  const std::string robot = fs::weakly_canonical(fs::path(robots_dir) / "tripod.json").string();
  const int jobs = 2;
  bool ok = true;

  // 1) the pool's speedup on real tasks
  const std::string sweep16 = (work / "tripod16.sweep.json").string();
  Status written = write_file_atomic(sweep16, R"({"robot": ")" + robot + R"(",
    "task": {"kind": "optimize", "gait": "walk", "iterations": )" + std::string(quick ? "0" : "2") + R"(},
    "design": "grid",
    "parameters": [{"path": "material.youngs_modulus", "values": [20000, 25000, 30000, 40000]},
                   {"path": "gaits.walk.target.speed", "values": [0.010, 0.0142, 0.018, 0.022]},
                   {"path": "gaits.walk.search_generations", "values": [0]}]})");
  if (!written) {
    std::printf("  %s\n", written.error().message.c_str());
    return false;
  }
  std::printf("  16-task Tripod sweep (optimize walk: 13 discovery seeds, %s Gauss-Newton iterations), %d processes ...\n",
              quick ? "0" : "2", jobs);
  std::fflush(stdout);
  const SweepRun local16 = run_local(sinew, sweep16, (work / "tripod16").string(), jobs);
  if (!local16.ok) {
    std::printf("  failed: %s\n", local16.note.c_str());
    ok = false;
  } else {
    std::printf("  wall %.1f s, sum of the 16 tasks' own times %.1f s (mean %.1f s): %.2fx on %d processes (target >= 1.8)\n",
                local16.wall, local16.task_sum, local16.task_sum / 16, local16.task_sum / local16.wall, jobs);
  }

  // 2) Slurm's overhead per task
  if (geteuid() != 0) {
    std::printf("  Slurm: skipped (scripts/slurm_local.sh needs root)\n");
    return ok;
  }
  const std::string state = (work / "slurm").string();
  const std::string script = std::string(SINEW_SOURCE_DIR) + "/scripts/slurm_local.sh";
  auto started = run_command({"bash", script, "start", state});
  if (!started || !started->exit.succeeded()) {
    std::printf("  Slurm did not start: %s\n", started ? started->err.c_str() : started.error().message.c_str());
    return false;
  }
  setenv("SLURM_CONF", (state + "/slurm.conf").c_str(), 1);
  const std::string short16 = (work / "short16.sweep.json").string();
  written = write_file_atomic(short16, R"({"robot": ")" + robot + R"(", "task": {"kind": "simulate", "steps": 10, "settle": false},
    "parameters": [{"path": "material.youngs_modulus", "range": [20000, 40000], "n": 16}]})");
  if (!written) {
    std::printf("  %s\n", written.error().message.c_str());
    return false;
  }
  const SweepRun slurm = run_slurm(sinew, short16, (work / "short16_slurm").string());
  const SweepRun local = run_local(sinew, short16, (work / "short16_local").string(), jobs);
  auto stopped = run_command({"bash", script, "stop", state});
  unsetenv("SLURM_CONF");
  if (!stopped || !stopped->exit.succeeded()) ok = false;
  if (!slurm.ok || !local.ok) {
    std::printf("  Slurm comparison failed: %s %s\n", slurm.note.c_str(), local.note.c_str());
    return false;
  }
  std::printf("  16 short tasks (10 Tripod steps, mean own time %.2f s): Slurm job array %.2f s (submit to the last "
              "result), local processes %.2f s: Slurm adds %.2f s per task (x %d CPUs / 16 tasks)\n",
              local.task_sum / 16, slurm.wall, local.wall, (slurm.wall - local.wall) * jobs / 16, jobs);
  std::error_code ec;
  fs::remove_all(work, ec);
  return ok;
}

}  // namespace sinew::bench
