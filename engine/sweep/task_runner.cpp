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
#include "common/atomic_file.hpp"
#include "io/result_io.hpp"
#include "io/trajectory_io.hpp"
#include "job/optimization_job.hpp"
#include "job/result_record.hpp"
#include "model/compile.hpp"
#include "opt/optimizer.hpp"
#include "sim/rollout.hpp"
#include "spec/robot_spec.hpp"
#include "sweep/process.hpp"

namespace sinew {

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// the optimize command's path (app/cmd_optimize.cpp), single-threaded
Status run_optimize_task(const SweepFolder& folder, int index, const RobotSpec& spec, const std::string& robot_bytes) {
  const SweepTaskSpec& task = folder.spec.task;
  GaitSettings gait = spec.gaits.at(task.gait);
  if (task.iterations) gait.iterations = *task.iterations;
  std::optional<Eigen::MatrixXd> warm;
  std::vector<std::string> warm_names;
  if (!task.warm_start.empty()) {
    auto prior = load_result(task.warm_start);
    if (!prior) return prior.error();
    warm = prior->keyframes;
    warm_names = prior->motor_names;
  }
  std::printf("task %d: optimize gait '%s' of '%s' (%d iterations at most)\n", index, gait.name.c_str(), spec.name.c_str(),
              gait.iterations);
  std::fflush(stdout);
  auto prepared = prepare_optimization(spec, nullptr, gait, warm, nullptr, warm_names);
  if (!prepared) return prepared.error();
  const int threads = 1;  // each task single-threaded: the sweep runs tasks side by side
  OptimizerOptions opt = optimizer_options_for(gait, warm.has_value(), threads);
  opt.method = task.method == "lbfgs" ? OptimizerMethod::kLbfgs : OptimizerMethod::kGaussNewton;
  opt.on_discovery = [](const DiscoveryProgress& p) {
    std::printf("discovery %-6s %2d: %3d rollouts (%d did not simulate)  best objective %.5e  speed %.2f BL/min  %.1f s\n",
                p.stage.c_str(), p.generation, p.evaluations, p.failed, p.best_objective, p.best_speed, p.seconds);
    std::fflush(stdout);
  };
  opt.on_iteration = [](const IterationReport& r, const Eigen::VectorXd&, const Trajectory&) {
    std::printf("iteration %2d: objective %.5e  %.2f s\n", r.iteration, r.objective, r.seconds);
    std::fflush(stdout);
  };
  auto res = optimize(prepared->problem, *prepared->param, prepared->z0, opt);
  if (!res) return res.error();
  const ResultRecord rec = make_result_record(*prepared->model, gait, *prepared->param, prepared->problem, *res,
                                              ResultSource{folder.robot_file(index), robot_bytes});
  if (Status st = save_result(folder.result_file(index), rec); !st) return st;
  const std::string csv = fs::path(folder.result_file(index)).replace_extension(".csv").string();
  if (Status st = write_file_atomic(csv, result_controls_csv(rec)); !st) return st;
  std::printf("task %d: objective %.6e, speed %.4f BL/min (%s)\n", index, rec.objective, rec.speed_body_lengths_per_min,
              res->stop_message().c_str());
  return ok_status();
}

// the simulate command's path (app/cmd_simulate.cpp): settle, roll out, write the trajectory
Status run_simulate_task(const SweepFolder& folder, int index, const RobotSpec& spec, const std::string& robot_bytes) {
  const SweepTaskSpec& task = folder.spec.task;
  const auto t0 = std::chrono::steady_clock::now();
  auto compiled = compile_model(spec);
  if (!compiled) return compiled.error();
  const std::shared_ptr<const Model> model = *compiled;
  int steps = task.steps ? *task.steps : model->default_steps;
  Eigen::MatrixXd controls = Eigen::MatrixXd::Zero(steps, model->num_motors());
  ControlMode mode = ControlMode::kContraction;
  if (!task.controls.empty()) {
    auto seq = load_controls(task.controls);
    if (!seq) return seq.error();
    if (!task.steps && seq->length() > 0) steps = seq->length();
    auto u = match_controls(*seq, *model, steps, task.controls);
    if (!u) return u.error();
    controls = std::move(*u);
    mode = seq->mode;
  }
  std::printf("task %d: simulate '%s' for %d steps\n", index, spec.name.c_str(), steps);
  std::fflush(stdout);
  Simulator sim(model);
  Eigen::VectorXd x0 = model->rest_positions();
  if (task.settle) {
    const SettleResult settled = settle(sim, x0);
    if (!succeeded(settled.status))
      return Error::solver("settling under gravity failed at step " + std::to_string(settled.steps) + ": " +
                           to_string(settled.status));
    x0 = settled.x;
  }
  const Trajectory tr = rollout(sim, x0, x0, controls, {}, mode);
  const TrajectoryRecord record = make_trajectory_record(*model, tr, folder.robot_file(index), steps);
  const std::string traj_path = folder.task_dir(index) + "/trajectory.json";
  if (Status st = save_trajectory(traj_path, record); !st) return st;
  if (tr.failed_step > 0) {
    const StepReport& r = tr.reports[static_cast<size_t>(tr.failed_step - 1)];
    return Error::solver("step " + std::to_string(tr.failed_step) + " of " + std::to_string(steps) +
                         " did not converge: " + to_string(r.status));
  }
  // a summary under the names optimize's result files use
  const Eigen::Vector3d c0 = record.com.front(), c1 = record.com.back();
  const double duration = steps * model->time_step;
  const double distance = std::hypot(c1.x() - c0.x(), c1.z() - c0.z());
  Json j;
  j["format"] = "sinew-sweep-simulation";
  j["version"] = 1;
  j["robot"] = {{"path", folder.robot_file(index)}, {"name", model->name}, {"hash_fnv1a64", fnv1a_hex(robot_bytes)},
                {"body_length", model->body_length}};
  j["trajectory"] = "trajectory.json";
  j["steps"] = steps;
  j["complete"] = tr.ok();
  j["com_start"] = {c0.x(), c0.y(), c0.z()};
  j["com_end"] = {c1.x(), c1.y(), c1.z()};
  j["speed_body_lengths_per_min"] = distance / model->body_length / duration * 60.0;
  j["timing"] = {{"total", seconds_since(t0)}};
  return write_file_atomic(folder.result_file(index), j.dump(1) + "\n");
}

Status run_calibrate_task(const SweepFolder& folder, int index, const RobotSpec& spec) {
  const SweepTaskSpec& task = folder.spec.task;
  auto fit = parse_parameter_list(task.fit);
  if (!fit) return fit.error();
  auto tracking = read_tracking_file(task.tracking);
  if (!tracking) return tracking.error();
  auto mesh = load_body_mesh(spec);
  if (!mesh) return mesh.error();
  auto model = compile_model(spec, *mesh);
  if (!model) return model.error();
  auto seq = load_controls(task.controls);
  if (!seq) return seq.error();
  ControlSequence played = *seq;  // a result's zero-slack controls, as `play` sends them
  if (!seq->values_post.empty() && !seq->values_post.front().empty()) played.values = seq->values_post;
  auto u = match_controls(played, **model, played.length(), task.controls);
  if (!u) return u.error();
  CalibrationOptions opt;
  opt.fit = *fit;
  opt.align_rigid = task.align_rigid;
  opt.time_offset = task.time_offset;
  if (task.iterations) opt.max_iterations = *task.iterations;
  opt.threads = 1;  // one core per task: the pool runs tasks side by side
  std::printf("task %d: calibrate '%s' (%s) on %s\n", index, spec.name.c_str(), task.fit.c_str(), task.tracking.c_str());
  std::fflush(stdout);
  auto rep = calibrate(spec, *mesh, *u, *tracking, opt, [&](const CalibrationIteration& it) {
    std::printf("task %d: iteration %d, rms marker error %.3f mm\n", index, it.iteration, it.rms_error_m * 1e3);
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
  status.pid = static_cast<long>(getpid());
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
