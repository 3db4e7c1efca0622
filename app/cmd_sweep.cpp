// sinew --headless sweep SWEEP.json --out DIR [--jobs N] [--retry-failed] [--check]
//                                          [--slurm [--submit] [--partition P] [--time T] [--cpus-per-task N]
//                                           [--throttle N] [--mem M] [--sbatch-line LINE ...]]
// sinew --headless sweep-task DIR --index I [--force]
// sinew --headless sweep-status DIR
// sinew --headless sweep-collect DIR [--no-plots]
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "common/atomic_file.hpp"
#include "svg_plot.hpp"
#include "sweep/collect.hpp"
#include "sweep/local_pool.hpp"
#include "sweep/process.hpp"
#include "sweep/slurm.hpp"
#include "sweep/sweep_folder.hpp"
#include "sweep/task_runner.hpp"

namespace sinew::cli {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
extern "C" void on_sweep_signal(int) { g_stop.store(true); }

std::string duration_text(double s) {
  if (s < 0) return "?";
  const long t = static_cast<long>(s + 0.5);
  if (t < 60) return format("%lds", t);
  if (t < 3600) return format("%ldm%02lds", t / 60, t % 60);
  return format("%ldh%02ldm", t / 3600, (t / 60) % 60);
}

// ---------------------------------------------------------------- collect

// a file name part from a field path: motors[*].spool_radius -> motors_all.spool_radius
std::string file_part(const std::string& path) {
  std::string s;
  for (char c : path) {
    if (c == '*') s += "all";
    else if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-') s += c;
    else if (c == '[') s += '_';
  }
  return s;
}

// an SVG per figure and numeric parameter: the figure against the parameter, one line per
// combination of the other parameters (a grid), or dots where there are too many (a sample)
int write_plots(const SweepFolder& folder, const SweepTable& t) {
  const fs::path dir = fs::path(folder.dir) / "plots";
  std::error_code ec;
  fs::create_directories(dir, ec);
  int written = 0;
  for (size_t p = 0; p < t.parameter_paths.size(); ++p) {
    // numeric parameters that vary (a one-value parameter fixes a field: nothing to plot against)
    bool numeric = true, varies = false;
    for (const auto& r : t.rows) {
      numeric = numeric && r.values[p].is_number();
      varies = varies || r.values[p] != t.rows.front().values[p];
    }
    if (!numeric || !varies) continue;
    for (size_t f = 0; f < t.figure_names.size(); ++f) {
      std::map<std::string, Series> groups;
      for (const auto& r : t.rows) {
        if (r.state != TaskState::kDone || !r.figures[f]) continue;
        std::string key;
        for (size_t q = 0; q < r.values.size(); ++q)
          if (q != p) key += (key.empty() ? "" : ", ") + t.parameter_paths[q] + " = " + sweep_value_text(r.values[q]);
        Series& s = groups[key];
        s.label = key.empty() ? "tasks" : key;
        s.x.push_back(r.values[p].get<double>());
        s.y.push_back(*r.figures[f]);
      }
      if (groups.empty()) continue;
      PlotSpec plot;
      plot.title = t.figure_names[f] + " against " + t.parameter_paths[p] + " (" + folder.name() + ")";
      plot.x_label = t.parameter_paths[p];
      plot.y_label = t.figure_names[f];
      const bool scatter = groups.size() > 8;
      if (scatter) {
        Series all;
        all.label = "tasks";
        all.dots = true;
        for (const auto& [k, s] : groups) {
          all.x.insert(all.x.end(), s.x.begin(), s.x.end());
          all.y.insert(all.y.end(), s.y.begin(), s.y.end());
        }
        plot.series.push_back(all);
      } else {
        int color = 0;
        for (auto& [k, s] : groups) {
          // in order of the parameter, a line through the points (a dot where there is only one)
          std::vector<size_t> order(s.x.size());
          for (size_t i = 0; i < order.size(); ++i) order[i] = i;
          std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s.x[a] < s.x[b]; });
          Series sorted;
          sorted.label = s.label;
          sorted.color = palette(color++);
          sorted.dots = s.x.size() == 1;
          for (size_t i : order) sorted.x.push_back(s.x[i]), sorted.y.push_back(s.y[i]);
          plot.series.push_back(sorted);
        }
      }
      plot.width = 900;
      const std::string path = (dir / (t.figure_names[f] + "__" + file_part(t.parameter_paths[p]) + ".svg")).string();
      if (write_file_atomic(path, render_svg(plot))) ++written;
    }
  }
  return written;
}

// writes DIR/table.csv (and the plots); prints a line
Result<SweepTable> collect(const SweepFolder& folder, bool plots) {
  SweepTable t = collect_sweep(folder);
  const std::string csv = folder.dir + "/table.csv";
  if (Status st = write_file_atomic(csv, sweep_table_csv(t)); !st) return st.error();
  const int n = plots ? write_plots(folder, t) : 0;
  std::printf("wrote %s (%d tasks: %d done, %d failed, %d to run)%s\n", csv.c_str(), folder.size(),
              t.count(TaskState::kDone), t.count(TaskState::kFailed),
              folder.size() - t.count(TaskState::kDone) - t.count(TaskState::kFailed),
              n > 0 ? format(" and %d plots in %s/plots", n, folder.dir.c_str()).c_str() : "");
  return t;
}

// ---------------------------------------------------------------- sweep

struct SweepOptions {
  std::string sweep, out;
  int jobs = 0;
  bool retry_failed = false, check = false;
  bool slurm = false, submit = false;
  SlurmOptions slurm_options;
};

int run_sweep(const SweepOptions& o) {
  const char* kName = "sweep";
  auto spec = load_sweep(o.sweep);
  if (!spec) return report_error(kName, spec.error());
  const std::vector<SweepPoint> points = expand_sweep(*spec);
  if (o.check) {
    // every task's robot file through the strict reader, nothing written
    auto base = read_file(spec->robot_path);
    if (!base) return report_error(kName, base.error());
    const Json robot = Json::parse(*base);
    for (const SweepPoint& pt : points)
      if (auto r = robot_for_task(*spec, robot, pt); !r) return report_error(kName, r.error());
    std::printf("%s: %d tasks, every one a valid robot file\n", o.sweep.c_str(), static_cast<int>(points.size()));
    return kExitOk;
  }
  auto folder = prepare_sweep_folder(*spec, o.out);
  if (!folder) return report_error(kName, folder.error());
  // tasks Slurm still has (a submission of this folder) are neither run here nor submitted again
  const std::vector<int> in_slurm = tasks_in_slurm(query_slurm(*folder));
  std::vector<int> todo;
  for (int i : tasks_to_run(*folder, o.retry_failed))
    if (std::find(in_slurm.begin(), in_slurm.end(), i) == in_slurm.end()) todo.push_back(i);
  std::printf("sweep %s: %d tasks in %s, %d to run%s\n", o.sweep.c_str(), folder->size(), folder->dir.c_str(),
              static_cast<int>(todo.size()),
              in_slurm.empty() ? "" : format(" (%d queued or running in Slurm)", static_cast<int>(in_slurm.size())).c_str());
  std::fflush(stdout);

  if (o.slurm) {
    SlurmOptions so = o.slurm_options;
    so.executable = self_executable();
    if (todo.empty()) {
      std::printf("nothing to run: every task is done%s\n", o.retry_failed ? "" : " or failed (--retry-failed runs the failed ones again)");
      return kExitOk;
    }
    const std::string path = sbatch_path(*folder);
    if (Status st = write_file_atomic(path, sbatch_script(*folder, todo, so)); !st) return report_error(kName, st.error());
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
    std::printf("wrote %s: a job array of %d tasks (--array=%s)\n", path.c_str(), static_cast<int>(todo.size()),
                slurm_array_ranges(todo).c_str());
    if (!o.submit) {
      std::printf("submit it with: sbatch %s   (the folder must be on a file system the nodes share)\n", path.c_str());
      return kExitOk;
    }
    auto id = submit_sbatch(*folder);
    if (!id) return report_error(kName, id.error());
    std::printf("submitted job %s; follow it with: sinew --headless sweep-status %s\n", id->c_str(), folder->dir.c_str());
    return kExitOk;
  }

  // local processes, each single-threaded (as the sbatch script has it: OpenMP and OpenBLAS
  // below CHOLMOD too); Ctrl-C stops the running tasks (they run again next time)
  setenv("OMP_NUM_THREADS", "1", 1);
  setenv("OPENBLAS_NUM_THREADS", "1", 1);
  struct sigaction sa{}, old_int{}, old_term{};
  sa.sa_handler = on_sweep_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  const bool tty = isatty(STDOUT_FILENO) == 1;
  LocalSweepOptions lo;
  lo.jobs = o.jobs;
  lo.retry_failed = o.retry_failed;
  lo.exclude = in_slurm;
  lo.executable = self_executable();
  lo.stop = &g_stop;
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  lo.on_progress = [&](const LocalSweepProgress& p) {
    const std::string line = format("[%d/%d] done %d, failed %d, running %d, left %d, about %s left", p.done + p.failed,
                                    p.to_run, p.done, p.failed, p.running, p.pending,
                                    p.eta_seconds < 0 ? "?" : duration_text(p.eta_seconds).c_str());
    if (p.finished_index >= 0) {
      const std::string what = p.finished.state == TaskState::kDone
                                   ? format("task %d done in %.1f s", p.finished_index, p.finished.seconds)
                                   : format("task %d %s: %s", p.finished_index, to_string(p.finished.state),
                                            p.finished.reason.c_str());
      if (tty) std::printf("\r\033[K%s\n%s", what.c_str(), line.c_str());
      else std::printf("%s\n%s\n", what.c_str(), line.c_str());
    } else if (tty) {
      std::printf("\r\033[K%s", line.c_str());
    }
    std::fflush(stdout);
  };
  std::printf("running on this machine, %d at a time, each task single-threaded\n", jobs);
  std::fflush(stdout);
  const LocalSweepSummary s = run_sweep_locally(*folder, lo);
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (tty) std::printf("\n");
  std::printf("%s: %d done, %d failed, %d interrupted, %d skipped (already recorded); wall %.1f s, tasks' own time %.1f s "
              "(%.2fx)\n",
              s.stopped ? "stopped" : "finished", s.done, s.failed, s.interrupted, s.skipped, s.wall_seconds,
              s.task_seconds, s.wall_seconds > 0 ? s.task_seconds / s.wall_seconds : 0.0);
  auto table = collect(*folder, true);
  if (!table) return report_error(kName, table.error());
  if (s.stopped) {
    std::printf("interrupted: run the same command again to run what is missing\n");
    return kExitFailed;
  }
  if (table->count(TaskState::kFailed) > 0) {
    std::printf("%d task%s failed (the reasons are in the table and in sweep-status)\n", table->count(TaskState::kFailed),
                table->count(TaskState::kFailed) == 1 ? "" : "s");
    return kExitFailed;
  }
  return kExitOk;
}

// ---------------------------------------------------------------- sweep-task

struct TaskOptions {
  std::string dir;
  int index = -1;
  bool worker = false, force = false;
};

int run_sweep_task_command(const TaskOptions& o) {
  const char* kName = "sweep-task";
  auto folder = open_sweep_folder(o.dir);
  if (!folder) return report_error(kName, folder.error());
  if (o.index < 0 || o.index >= folder->size())
    return report_error(kName, format("--index %d: the sweep in %s has tasks 0..%d", o.index, o.dir.c_str(), folder->size() - 1),
                        kExitBadInput);
  if (o.worker) {
    Status st = run_sweep_task(*folder, o.index);
    if (st) return kExitOk;
    // the reason, for the supervisor's record (stderr goes to the task's log as well)
    if (Status w = write_file_atomic(task_error_file(*folder, o.index), st.error().message); !w)
      report_error(kName, w.error());
    return report_error(kName, st.error());
  }
  const TaskStatus before = read_task_status(*folder, o.index);
  if (before.state == TaskState::kDone && !o.force) {
    std::printf("task %d is already done (%s); --force runs it again\n", o.index, folder->result_file(o.index).c_str());
    return kExitOk;
  }
  SuperviseOptions so;
  so.executable = self_executable();
  const char* job = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  if (job && task) so.runner = std::string("slurm ") + job + "_" + task;
  const TaskStatus s = supervise_sweep_task(*folder, o.index, so);
  std::printf("task %d %s in %.1f s%s%s\n", o.index, to_string(s.state), s.seconds, s.reason.empty() ? "" : ": ",
              s.reason.c_str());
  return s.state == TaskState::kDone ? kExitOk : kExitFailed;
}

// ---------------------------------------------------------------- sweep-status

int run_sweep_status(const std::string& dir) {
  const char* kName = "sweep-status";
  auto folder = open_sweep_folder(dir);
  if (!folder) return report_error(kName, folder.error());
  const SweepTable t = collect_sweep(*folder);
  const SlurmView slurm = query_slurm(*folder);
  const int done = t.count(TaskState::kDone), failed = t.count(TaskState::kFailed);
  const int running = t.count(TaskState::kRunning), interrupted = t.count(TaskState::kInterrupted);
  int queued = 0;
  for (const auto& r : t.rows)
    if (r.state == TaskState::kMissing || r.state == TaskState::kInterrupted)
      if (auto it = slurm.states.find(r.index); it != slurm.states.end() && it->second == "PENDING") ++queued;
  std::printf("%s: %d tasks: %d done, %d failed, %d running, %d interrupted, %d not run%s\n", folder->dir.c_str(),
              folder->size(), done, failed, running, interrupted, folder->size() - done - failed - running - interrupted,
              queued > 0 ? format(" (%d of them queued in Slurm)", queued).c_str() : "");
  const auto jobs = submitted_jobs(*folder);
  if (!jobs.empty()) {
    std::string list;
    for (const auto& j : jobs) list += (list.empty() ? "" : ", ") + j;
    std::printf("Slurm jobs: %s%s\n", list.c_str(), slurm.note.empty() ? "" : (" (" + slurm.note + ")").c_str());
  }
  double sum = 0;
  for (const auto& r : t.rows) {
    if (r.state == TaskState::kDone) {
      sum += r.figures.back().value_or(0);
      continue;
    }
    std::string line = format("  task %d: %s", r.index, to_string(r.state));
    if (auto it = slurm.states.find(r.index); it != slurm.states.end()) line += " (Slurm: " + it->second + ")";
    if (!r.reason.empty()) line += ": " + r.reason;
    if (r.state != TaskState::kMissing || slurm.states.count(r.index)) std::printf("%s\n", line.c_str());
  }
  if (done > 0) std::printf("mean task time %.1f s\n", sum / done);
  return kExitOk;
}

}  // namespace

std::function<int()> attach_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  app.add_option("SWEEP", o->sweep, "sweep file (JSON: robot, task, design, parameters)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", o->out, "the sweep's folder: results, status, table (on a shared file system for Slurm)");
  app.add_option("--jobs", o->jobs, "local processes at once (default: the number of cores)")->check(CLI::Range(1, 1024));
  app.add_flag("--retry-failed", o->retry_failed, "run the tasks that failed before again too");
  app.add_flag("--check", o->check, "only check the sweep file and every task's robot file; write nothing");
  app.add_flag("--slurm", o->slurm, "write DIR/sweep.sbatch, a Slurm job array of the tasks still to run, instead of running them");
  app.add_flag("--submit", o->submit, "with --slurm: submit it with sbatch and print the job id");
  app.add_option("--partition", o->slurm_options.partition, "with --slurm: #SBATCH --partition");
  app.add_option("--time", o->slurm_options.time_limit, "with --slurm: #SBATCH --time, a time limit per task (e.g. 00:30:00)");
  app.add_option("--cpus-per-task", o->slurm_options.cpus_per_task, "with --slurm: #SBATCH --cpus-per-task (default 1)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--throttle", o->slurm_options.throttle, "with --slurm: at most N array tasks at once (--array=...%N)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--mem", o->slurm_options.memory, "with --slurm: #SBATCH --mem (e.g. 2G)");
  app.add_option("--sbatch-line", o->slurm_options.extra, "with --slurm: another #SBATCH line (repeatable), e.g. --sbatch-line='--account=lab'");
  return [o]() -> int {
    if (!o->check && o->out.empty()) return report_error("sweep", "--out DIR is required (the sweep's folder)", kExitBadInput);
    if (o->submit && !o->slurm) return report_error("sweep", "--submit goes with --slurm", kExitBadInput);
    return run_sweep(*o);
  };
}

std::function<int()> attach_sweep_task(CLI::App& app) {
  auto o = std::make_shared<TaskOptions>();
  app.add_option("DIR", o->dir, "the sweep's folder")->required();
  app.add_option("--index", o->index, "the task (0-based; a Slurm array index)")->required();
  app.add_flag("--force", o->force, "run it even if it is done");
  app.add_flag("--worker", o->worker, "internal: do the work in this process (sweep-task without it supervises a worker)");
  return [o] { return run_sweep_task_command(*o); };
}

std::function<int()> attach_sweep_status(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  app.add_option("DIR", *dir, "the sweep's folder")->required();
  return [dir] { return run_sweep_status(*dir); };
}

std::function<int()> attach_sweep_collect(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto no_plots = std::make_shared<bool>(false);
  app.add_option("DIR", *dir, "the sweep's folder")->required();
  app.add_flag("--no-plots", *no_plots, "only the table");
  return [dir, no_plots]() -> int {
    auto folder = open_sweep_folder(*dir);
    if (!folder) return report_error("sweep-collect", folder.error());
    auto t = collect(*folder, !*no_plots);
    if (!t) return report_error("sweep-collect", t.error());
    return kExitOk;
  };
}

}  // namespace sinew::cli
