// sinew --headless simulate ROBOT.json --out TRAJECTORY.json [--controls FILE] [--steps N] [--vtu DIR] [--no-settle]
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "io/controls_io.hpp"
#include "io/trajectory_io.hpp"
#include "job/simulate_task.hpp"
#include "io/vtu_io.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::cli {
namespace {

constexpr const char* kName = "simulate";

struct SimulateOptions {
  std::string robot;
  std::string controls;
  std::string out;
  std::string vtu;
  int steps = -1;
  bool no_settle = false;
};

// progress on stderr: one updating line on a terminal, plain lines otherwise
class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(isatty(STDERR_FILENO) == 1) {}
  ~Progress() { finish(); }

  void update(int step, const StepReport& r, double mean_ms) {
    if (step % 10 != 0 && step != total_) return;
    const std::string line = format("step %d/%d  Newton iterations %d  %.1f ms/step", step, total_, r.iterations,
                                    mean_ms);
    if (tty_) {
      std::fprintf(stderr, "\r%s\033[K", line.c_str());
      open_line_ = true;
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }
  void finish() {
    if (open_line_) std::fputc('\n', stderr);
    open_line_ = false;
  }

 private:
  int total_;
  bool tty_;
  bool open_line_ = false;
};

std::string mm(const Eigen::Vector3d& v) { return format("(%.3f, %.3f, %.3f) mm", 1e3 * v.x(), 1e3 * v.y(), 1e3 * v.z()); }

int run_simulate(const SimulateOptions& o) {
  const Stopwatch total;

  // check the outputs first so a long simulation is not lost to a typo
  if (Status s = check_output_file(o.out, "--out"); !s) return report_error(kName, s.error());
  if (!o.vtu.empty())
    if (Status s = ensure_output_folder(o.vtu, "--vtu"); !s) return report_error(kName, s.error());

  Result<RobotSpec> spec = load_robot(o.robot);
  if (!spec) return report_error(kName, spec.error());
  SimulateTaskRequest req;
  req.spec = std::move(*spec);
  req.robot_path = o.robot;
  req.controls_path = o.controls;
  req.steps = o.steps > 0 ? o.steps : 0;
  req.settle = !o.no_settle;
  SimulateTaskSink sink;
  std::optional<Progress> progress;
  double step_seconds = 0;
  sink.loaded = [&](const Model& model, int steps, int controls_length) {
    std::printf("robot '%s': %d nodes, %d tets, %d motors, time step %g s\n", model.name.c_str(), model.num_nodes(),
                static_cast<int>(model.mesh.tets.rows()), model.num_motors(), model.time_step);
    if (!o.controls.empty())
      std::printf("controls: %s (%d steps in the file%s)\n", o.controls.c_str(), controls_length,
                  controls_length < steps ? ", the last values are held" : "");
    else
      std::printf("controls: none (all motors at zero)\n");
    std::fflush(stdout);
  };
  sink.settled = [&](const SettleResult& settled, double seconds) {
    std::printf("settled in %d steps (%.2f s), fastest node %.2g m/s\n", settled.steps, seconds, settled.max_speed);
  };
  sink.rolling_out = [&](int steps) {
    std::printf("simulating %d steps (%.3f s of robot time)\n", steps, steps * req.spec.simulation.time_step);
    std::fflush(stdout);
    progress.emplace(steps);
  };
  sink.step = [&](int k, const StepReport& r) {
    step_seconds += r.seconds;
    progress->update(k, r, 1e3 * step_seconds / k);
  };
  auto outcome = run_simulate_task(req, sink);
  if (progress) progress->finish();
  if (!outcome) {
    if (outcome.error().code == ErrorCode::kSolver)  // the robot did not settle
      return report_error(kName, outcome.error().message + " (or skip settling with --no-settle)", kExitFailed);
    return report_error(kName, outcome.error());
  }
  const std::shared_ptr<const Model>& model = outcome->model;
  const Trajectory& tr = outcome->trajectory;
  const int steps = outcome->steps;
  const double sim_seconds = outcome->rollout_seconds;

  // write what was computed, complete or not
  const TrajectoryRecord& record = outcome->record;
  int exit_code = kExitOk;
  if (Status s = save_trajectory(o.out, record); !s) exit_code = report_error(kName, s.error().message, kExitFailed);
  if (!o.vtu.empty()) {
    if (Status s = write_vtu_animation(o.vtu, model->mesh, tr.states, model->time_step); !s)
      exit_code = report_error(kName, s.error().message, kExitFailed);
    else
      std::printf("wrote %d ParaView frames to %s (open %s/motion.pvd)\n", static_cast<int>(tr.states.size()),
                  o.vtu.c_str(), o.vtu.c_str());
  }

  // summary
  const int taken = tr.steps();
  int max_iterations = 0;
  double sum_iterations = 0;
  for (const StepReport& r : tr.reports) {
    max_iterations = std::max(max_iterations, r.iterations);
    sum_iterations += r.iterations;
  }
  const Eigen::Vector3d c0 = record.com.front(), c1 = record.com.back();
  std::printf("%s %d of %d steps in %.2f s\n", tr.ok() ? "simulated" : "stopped after", taken, steps, sim_seconds);
  std::printf("centre of mass: %s -> %s, displacement %s, |d| = %.3f mm\n", mm(c0).c_str(), mm(c1).c_str(),
              mm(c1 - c0).c_str(), 1e3 * (c1 - c0).norm());
  if (taken > 0) {
    std::printf("Newton iterations per step: mean %.2f, max %d\n", sum_iterations / taken, max_iterations);
    std::printf("time per step: mean %.2f ms\n", 1e3 * step_seconds / taken);
  }
  if (exit_code == kExitOk)
    std::printf("wrote %s (%d states%s)\n", o.out.c_str(), static_cast<int>(tr.states.size()),
                tr.ok() ? "" : ", marked \"complete\": false");
  std::printf("total: %.2f s\n", total.seconds());
  std::fflush(stdout);

  if (const std::string failed = failed_step_message(*outcome); !failed.empty()) {
    report_error(kName, failed, kExitFailed);
    return kExitFailed;
  }
  return exit_code;
}

}  // namespace

std::function<int()> attach_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  app.add_option("ROBOT", o->robot, "robot file (JSON, e.g. robots/NAME.json)")->required();
  app.add_option("--out", o->out, "trajectory file to write (JSON, \"format\": \"sinew-trajectory\")")->required();
  app.add_option("--controls", o->controls,
                 "motor controls, one value per step: JSON {\"dt\": s, \"motors\": [{\"name\": .., \"u\": [..]}]} "
                 "(or an optimization result with such an object under \"controls\"), or CSV with the header "
                 "step,<motor names>. Default: all motors at zero");
  app.add_option("--steps", o->steps,
                 "number of steps (default: the length of --controls, else the robot's simulation.steps); "
                 "short controls hold their last value")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--vtu", o->vtu, "folder for ParaView frames (frame_0000.vtu ... and motion.pvd); created if needed");
  app.add_flag("--no-settle", o->no_settle,
               "start from the rest shape instead of first letting the robot come to rest under gravity");
  return [o] { return run_simulate(*o); };
}

}  // namespace sinew::cli
