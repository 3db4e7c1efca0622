// G) Time to a gait (sinew_bench --only gaits): the whole path a new design takes, from
// the default start (no hand-made guess) through gait discovery to Gauss-Newton, as
// `sinew --headless optimize ROBOT.json --gait walk` runs it (optimizer_options_for, 2
// threads). It reports when the walk first reaches the paper's Table I speed (the gait's
// own target speed), how long discovery took, and where it ends.
#include <chrono>
#include <cstdio>
#include <string>

#include "job/optimization_job.hpp"
#include "opt/optimizer.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::bench {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

bool time_to_gait(const std::string& path, const char* label, double paper_speed, int threads) {
  auto spec = load_robot(path);
  if (!spec) {
    std::printf("  %s: %s\n", label, spec.error().message.c_str());
    return false;
  }
  if (!spec->gaits.count("walk")) {
    std::printf("  %s: no 'walk' gait\n", label);
    return false;
  }
  const GaitSettings gait = spec->gaits.at("walk");
  const auto t0 = Clock::now();
  auto prepared = prepare_optimization(*spec, nullptr, gait, std::nullopt);
  if (!prepared) {
    std::printf("  %s: %s\n", label, prepared.error().message.c_str());
    return false;
  }
  const double setup_s = since(t0);
  const Model& model = *prepared->model;
  OptimizerOptions opt = optimizer_options_for(gait, false, threads);
  double reached_s = -1;
  int reached_it = -1;
  opt.on_iteration = [&](const IterationReport& r, const Eigen::VectorXd&, const Trajectory& tr) {
    if (reached_s >= 0) return;
    if (speed_body_lengths_per_minute(model, tr, gait.timing, &gait.target) >= paper_speed) {
      reached_s = since(t0);
      reached_it = r.iteration;
    }
  };
  auto res = optimize(prepared->problem, *prepared->param, prepared->z0, opt);
  if (!res) {
    std::printf("  %s: %s\n", label, res.error().message.c_str());
    return false;
  }
  const double total_s = since(t0);
  const double speed = speed_body_lengths_per_minute(model, res->trajectory, gait.timing, &gait.target);
  std::printf("  %s: %d nodes, %d parameters; target %.1f mm/s (%.2f BL/min, the paper's %.1f)\n", label,
              model.num_nodes(), prepared->param->num_parameters(), gait.target.speed * 1e3,
              gait.target.speed / model.body_length * 60, paper_speed);
  std::printf("    %-44s %8.1f s\n", "settling and set-up", setup_s);
  if (res->discovery)
    std::printf("    %-44s %8.1f s   (%d rollouts, %d CMA-ES generations; best: %s, %.2f BL/min)\n", "gait discovery",
                res->discovery->seconds, res->discovery->evaluations, res->discovery->generations,
                res->discovery->best_origin.c_str(), res->discovery->speed);
  std::printf("    %-44s %8.2f s   (rollout %.2f s, sensitivity pass %.2f s)\n", "seconds per Gauss-Newton iteration",
              res->mean_iteration_seconds, res->mean_rollout_seconds, res->mean_sensitivity_seconds);
  if (reached_s >= 0)
    std::printf("    %-44s %8.1f s   (iteration %d; target <= 120 s)\n", "time to the paper's speed", reached_s, reached_it);
  else std::printf("    %-44s %8s     (not reached)\n", "time to the paper's speed", "-");
  std::printf("    %-44s %8.1f s   (%d iterations, %s)\n", "total", total_s,
              static_cast<int>(res->iterations.size()) - 1, res->stop_message().c_str());
  std::printf("    %-44s %8.2f BL/min (%.1f mm/s), cycles 3-4: %.2f (%.0f%%)\n", "final speed, cycles 1-2", speed,
              speed * model.body_length / 60 * 1e3, res->speed_cycles_34,
              res->speed_cycles_12 > 0 ? 100 * res->speed_cycles_34 / res->speed_cycles_12 : 0.0);
  std::fflush(stdout);
  return true;
}

bool run_gaits_bench(const std::string& robots_dir) {
  std::printf("\nG) time to a gait from the default start (discovery + Gauss-Newton, 2 threads)\n");
  bool ok = time_to_gait(robots_dir + "/puppy.json", "Puppy walk", 8.6, 2);
  ok = time_to_gait(robots_dir + "/tripod.json", "Tripod walk", 6.1, 2) && ok;
  return ok;
}

}  // namespace sinew::bench
