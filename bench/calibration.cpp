// I) Calibration (sinew_bench --only calibration): the Puppy's full walk (168 steps, its
// shipped result's zero-slack controls) simulated with known parameters and Kelvin-Voigt
// damping on, seen by 8 markers with 0.5 mm Gaussian noise; the fit of Young's modulus,
// friction and damping starts a factor of 2 off each. Reports the recovered values' errors,
// the marker error before and after, iterations and the wall time (target <= 60 s on 2 cores).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "calib/calibrate.hpp"
#include "io/result_io.hpp"
#include "model/compile.hpp"

namespace sinew::bench {

bool run_calibration_bench(const std::string& robots_dir) {
  std::printf("\n== Calibration: the Puppy's walk, 8 markers, 0.5 mm noise, 3 parameters from a factor of 2 off ==\n");
  auto spec = load_robot(robots_dir + "/puppy.json");
  auto result = load_result(robots_dir + "/puppy_walk_result.json");
  if (!spec || !result) {
    std::printf("  cannot read the Puppy or its walk: %s\n", (!spec ? spec.error() : result.error()).message.c_str());
    return false;
  }
  auto mesh = load_body_mesh(*spec);
  if (!mesh) {
    std::printf("  %s\n", mesh.error().message.c_str());
    return false;
  }
  RobotSpec truth = *spec;
  truth.markers = spread_markers(*mesh);
  truth.material.damping = 300.0;  // Pa s
  const Eigen::MatrixXd& u = result->controls_post.size() ? result->controls_post : result->controls;
  auto sim = simulate_markers(truth, *mesh, u);
  if (!sim) {
    std::printf("  the true parameters do not simulate: %s\n", sim.error().message.c_str());
    return false;
  }
  std::vector<std::string> names;
  for (const auto& m : truth.markers) names.push_back(m.name);
  const TrackingData track = synthetic_tracking(*sim, names, truth.simulation.time_step, 0.5e-3, 2026);
  RobotSpec start = truth;
  start.material.youngs_modulus *= 2;
  start.ground.friction /= 2;
  start.material.damping *= 2;
  CalibrationOptions opt;
  opt.fit = {ModelParameter::kYoungsModulus, ModelParameter::kFriction, ModelParameter::kDamping};
  opt.threads = 2;
  const auto t0 = std::chrono::steady_clock::now();
  auto rep = calibrate(start, *mesh, u, track, opt, [](const CalibrationIteration& it) {
    std::printf("  iteration %2d: rms %.3f mm  E %.1f kPa  friction %.1f  damping %.1f Pa s  (%.1f s)\n", it.iteration,
                it.rms_error_m * 1e3, it.values[0] * 1e-3, it.values[1], it.values[2], it.seconds);
    std::fflush(stdout);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!rep) {
    std::printf("  failed: %s\n", rep.error().message.c_str());
    return false;
  }
  const double truths[] = {truth.material.youngs_modulus, truth.ground.friction, truth.material.damping};
  const double targets[] = {2, 5, 10};
  std::printf("\n| parameter | true | start | fitted | +- std error | error | target |\n|---|---|---|---|---|---|---|\n");
  bool met = true;
  for (size_t j = 0; j < rep->parameters.size(); ++j) {
    const ParameterFit& p = rep->parameters[j];
    const double err = 100 * std::abs(p.value / truths[j] - 1);
    met = met && err <= targets[j];
    std::printf("| %s | %.5g | %.5g | %.5g | %.3g | %.2f%% | <= %.0f%% |\n", p.name.c_str(), truths[j], p.initial, p.value,
                p.std_error, err, targets[j]);
  }
  std::printf("\nrms marker error %.3f mm -> %.3f mm (noise alone: %.3f mm) over %d observations; %zu iterations (%s)\n",
              rep->rms_error_before_m * 1e3, rep->rms_error_after_m * 1e3, std::sqrt(3.0) * 0.5, rep->observations,
              rep->iterations.size() - 1, rep->stop_reason.c_str());
  std::printf("calibration wall time: %.1f s (target <= 60 s on 2 cores)%s\n", wall, met ? "" : "; a recovery target missed");
  return true;
}

}  // namespace sinew::bench
