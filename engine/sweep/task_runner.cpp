#include "sweep/task_runner.hpp"


#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "calib/calibrate.hpp"
#include "calib/calibration_file.hpp"
#include "common/atomic_file.hpp"
#include "io/result_io.hpp"
#include "io/trajectory_io.hpp"
#include "job/calibrate_task.hpp"
#include "job/optimize_task.hpp"
#include "job/simulate_task.hpp"
#include "model/compile.hpp"
#include "opt/optimizer.hpp"
#include "sim/rollout.hpp"
#include "spec/robot_spec.hpp"
#include "sweep/process.hpp"
#include "sweep/task_summary.hpp"

namespace sinew {

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// the optimize command's run (job/optimize_task.hpp), single-threaded
Status run_optimize_task(const SweepFolder& folder, int index, const RobotSpec& spec, const std::string& robot_bytes) {
  const SweepTaskSpec& task = folder.spec.task;
  OptimizeTaskRequest req;
  req.spec = spec;
  req.gait = spec.gaits.at(task.gait);
  if (task.iterations) req.gait.iterations = *task.iterations;
  req.method = task.method == "lbfgs" ? OptimizerMethod::kLbfgs : OptimizerMethod::kGaussNewton;
  req.threads = 1;  // each task single-threaded: the sweep runs tasks side by side
  req.source = ResultSource{folder.robot_file(index), robot_bytes};
  if (!task.warm_start.empty())
    if (Status st = load_warm_start(task.warm_start, req); !st) return st;
  const GaitSettings& gait = req.gait;
  std::printf("task %d: optimize gait '%s' of '%s' (%d iterations at most)\n", index, gait.name.c_str(), spec.name.c_str(),
              gait.iterations);
  std::fflush(stdout);
  std::shared_ptr<const Model> model;
  OptimizeTaskSink sink;
  sink.prepared = [&](const PreparedOptimization& p) { model = p.model; };
  sink.discovery = [](const DiscoveryProgress& p) {
    std::printf("%s\n", discovery_progress_text(p).c_str());
    std::fflush(stdout);
  };
  sink.iteration = [&](const IterationReport& r, const Eigen::VectorXd&, const Trajectory& tr) {
    const double speed = speed_body_lengths_per_minute(*model, tr, gait.timing, &gait.target);
    std::printf("%s\n", iteration_progress_text(r, speed, gait.iterations).c_str());
    std::fflush(stdout);
  };
  auto out = run_optimize_task(req, sink);
  if (!out) return out.error();
  if (Status st = save_optimization_result(folder.result_file(index), out->record); !st) return st;
  std::printf("task %d: objective %.6e, speed %.4f BL/min (%s)\n", index, out->record.objective,
              out->record.speed_body_lengths_per_min, out->result.stop_message().c_str());
  return ok_status();
}

// the simulate command's run (job/simulate_task.hpp)
Status run_simulate_task(const SweepFolder& folder, int index, const RobotSpec& spec, const std::string& robot_bytes) {
  const SweepTaskSpec& task = folder.spec.task;
  const auto t0 = std::chrono::steady_clock::now();
  SimulateTaskRequest req;
  req.spec = spec;
  req.robot_path = folder.robot_file(index);
  req.controls_path = task.controls;
  req.steps = task.steps ? *task.steps : 0;
  req.settle = task.settle;
  SimulateTaskSink sink;
  sink.rolling_out = [&](int steps) {
    std::printf("task %d: simulate '%s' for %d steps\n", index, spec.name.c_str(), steps);
    std::fflush(stdout);
  };
  auto outcome = run_simulate_task(req, sink);
  if (!outcome) return outcome.error();
  const std::shared_ptr<const Model> model = outcome->model;
  const TrajectoryRecord& record = outcome->record;
  const Trajectory& tr = outcome->trajectory;
  const int steps = outcome->steps;
  const std::string traj_path = folder.task_dir(index) + "/trajectory.json";
  if (Status st = save_trajectory(traj_path, record); !st) return st;
  if (const std::string failed = failed_step_message(*outcome); !failed.empty()) return Error::solver(failed);
  // a summary under the names optimize's result files use
  const Eigen::Vector3d c0 = record.com.front(), c1 = record.com.back();
  const double duration = steps * model->time_step;
  const double distance = std::hypot(c1.x() - c0.x(), c1.z() - c0.z());
  SimulationSummary summary;
  summary.robot = {folder.robot_file(index), model->name, fnv1a_hex(robot_bytes), model->body_length};
  summary.steps = steps;
  summary.complete = tr.ok();
  summary.com_start = c0;
  summary.com_end = c1;
  summary.speed_body_lengths_per_min = distance / model->body_length / duration * 60.0;
  summary.timing.total = seconds_since(t0);
  return save_simulation_summary(folder.result_file(index), summary);  // its trajectory: "trajectory.json"
}

Status run_calibrate_task(const SweepFolder& folder, int index, const RobotSpec& spec) {
  const SweepTaskSpec& task = folder.spec.task;
  auto fit = parse_parameter_list(task.fit);
  if (!fit) return fit.error();
  auto inputs = load_calibration_inputs(spec, task.tracking, task.controls);
  if (!inputs) return inputs.error();
  CalibrationOptions opt;
  opt.fit = *fit;
  opt.align_rigid = task.align_rigid;
  opt.time_offset = task.time_offset;
  if (task.iterations) opt.max_iterations = *task.iterations;
  opt.threads = 1;  // one core per task: the pool runs tasks side by side
  std::printf("task %d: calibrate '%s' (%s) on %s\n", index, spec.name.c_str(), task.fit.c_str(), task.tracking.c_str());
  std::fflush(stdout);
  auto rep = calibrate(spec, inputs->mesh, inputs->controls, inputs->tracking, opt, [&](const CalibrationIteration& it) {
    std::printf("task %d: %s\n", index, calibration_progress_text(it, *fit).c_str());
    std::fflush(stdout);
  });
  if (!rep) return rep.error();
  return write_file_atomic(folder.result_file(index), calibration_to_json(*rep, folder.robot_file(index), task.tracking));
}

// the supervisor's view of signals: the first SIGINT / SIGTERM, passed on to the worker
std::atomic<int> g_signal{0};
std::atomic<pid_t> g_worker{0};

extern "C" void sweep_task_on_signal(int sig) {
  g_signal.store(sig);
  const pid_t w = g_worker.load();
  if (w > 0) kill(w, sig);
}

}  // namespace

std::string task_error_file(const SweepFolder& folder, int index) { return folder.task_dir(index) + "/error.txt"; }

Status run_sweep_task(const SweepFolder& folder, int index) {
  if (index < 0 || index >= folder.size())
    return Error::invalid("--index " + std::to_string(index) + ": the sweep has tasks 0.." + std::to_string(folder.size() - 1));
  auto bytes = read_file(folder.robot_file(index));
  if (!bytes) return bytes.error();
  auto spec = load_robot(folder.robot_file(index));
  if (!spec) return spec.error();
  // what is swept, for the log
  for (size_t p = 0; p < folder.parameter_paths.size(); ++p)
    std::printf("task %d: %s = %s\n", index, folder.parameter_paths[p].c_str(),
                sweep_value_text(folder.points[static_cast<size_t>(index)].values[p]).c_str());
  if (folder.spec.task.kind == SweepTaskKind::kOptimize) return run_optimize_task(folder, index, *spec, *bytes);
  if (folder.spec.task.kind == SweepTaskKind::kCalibrate) return run_calibrate_task(folder, index, *spec);
  return run_simulate_task(folder, index, *spec, *bytes);
}

TaskStatus supervise_sweep_task(const SweepFolder& folder, int index, const SuperviseOptions& options) {
  TaskStatus status;
  status.host = host_name();
  status.pid = static_cast<int>(getpid());
  status.started = utc_now_iso();
  status.runner = options.runner;
  status.state = TaskState::kRunning;
  std::error_code ec;
  // nothing of an earlier attempt may pass for this one's
  for (const std::string& f : {task_error_file(folder, index), folder.result_file(index),
                               fs::path(folder.result_file(index)).replace_extension(".csv").string(),
                               folder.task_dir(index) + "/trajectory.json"})
    fs::remove(f, ec);
  if (Status st = write_task_status(folder, index, status); !st)
    std::fprintf(stderr, "sweep-task %d: %s\n", index, st.error().message.c_str());

  struct sigaction sa{}, old_int{}, old_term{};
  sa.sa_handler = sweep_task_on_signal;
  sigemptyset(&sa.sa_mask);
  g_signal.store(0);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  const auto t0 = std::chrono::steady_clock::now();
  auto pid = spawn_process({options.executable, "--headless", "sweep-task", folder.dir, "--index", std::to_string(index),
                            "--worker"},
                           folder.log_file(index));
  ProcessExit exit;
  if (pid) {
    g_worker.store(*pid);
    if (g_signal.load() != 0) kill(*pid, g_signal.load());  // a signal before the worker was known
    exit = wait_process(*pid);
    g_worker.store(0);
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);

  status.seconds = seconds_since(t0);
  status.finished = utc_now_iso();
  status.pid = 0;
  status.exit_code = exit.exited() ? exit.exit_code : 128 + exit.signal;
  auto reason = read_file(task_error_file(folder, index));
  fs::remove(task_error_file(folder, index), ec);
  if (!pid) {
    status.state = TaskState::kFailed;
    status.reason = "the worker could not start: " + pid.error().message;
  } else if (g_signal.load() != 0) {
    status.state = TaskState::kInterrupted;
    status.reason = std::string("stopped by ") + (g_signal.load() == SIGINT ? "SIGINT" : "SIGTERM") +
                    " (Ctrl-C, the sweep stopped, a time limit or scancel); it runs again when the sweep is started again";
  } else if (exit.succeeded() && fs::exists(folder.result_file(index), ec)) {
    status.state = TaskState::kDone;
  } else {
    status.state = TaskState::kFailed;
    if (exit.signal != 0)
      status.reason = "crashed: " + describe(exit) + "; see " + folder.log_file(index);
    else if (reason && !reason->empty())
      status.reason = *reason;
    else
      status.reason = "the worker ended with " + describe(exit) + " without a result; see " + folder.log_file(index);
  }
  if (Status st = write_task_status(folder, index, status); !st) {
    std::fprintf(stderr, "sweep-task %d: %s\n", index, st.error().message.c_str());
    status.state = TaskState::kFailed;
    status.reason = "its status could not be written: " + st.error().message;
  }
  return status;
}

}  // namespace sinew
