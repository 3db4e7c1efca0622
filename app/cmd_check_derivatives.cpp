// sinew --headless check-derivatives ROBOT.json [--columns N] [--seed S] [--trajectory] [--design]
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "control/parameterization.hpp"
#include "diff/design_check.hpp"
#include "diff/finite_difference.hpp"
#include "diff/trajectory_check.hpp"
#include "model/cable_design.hpp"
#include "model/compile.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::cli {
namespace {

constexpr const char* kName = "check-derivatives";

struct CheckOptions {
  std::string robot;
  int columns = DerivativeCheckOptions{}.max_columns;
  unsigned seed = DerivativeCheckOptions{}.seed;
  bool trajectory = false;
  int prep = 4, cycle = 12;
  bool symmetric = false;
  bool design = false;
  int design_columns = 4;
};

// the cable points' design derivatives: the cable energy's mixed derivative d(grad E)/dd and
// dGamma/dd against central differences, and dx_k/dd of whole rollouts (through the settling)
int check_design(const std::shared_ptr<const Model>& model, const CheckOptions& o) {
  const Stopwatch sw;
  if (model->cables.empty())
    return report_error(kName, Error::invalid("--design checks the derivatives in the cable points, and the robot has no "
                                              "cables: add one, or leave out --design"));
  std::printf("\ndesign derivatives (cable points, 2 tangent-plane offsets each: %d parameters)\n",
              cable_design(*model).num_parameters());
  double worst = 0;
  for (ControlMode mode : {ControlMode::kContraction, ControlMode::kTension}) {
    DesignEnergyCheckOptions e;
    e.seed = o.seed;
    e.mode = mode;
    const DesignEnergyCheck c = check_design_energy_derivatives(*model, e);
    std::printf("cable energy (%s): d(grad E)/dd error %.3e, dGamma/dd error %.3e over %d columns\n",
                mode == ControlMode::kContraction ? "contraction" : "tension", c.gradient_error, c.gamma_error, c.columns);
    worst = std::max({worst, c.gradient_error, c.gamma_error});
  }
  DesignTrajectoryCheckOptions t;
  t.timing = {o.prep, o.cycle, 4};
  t.seed = o.seed;
  t.max_columns = o.design_columns;
  std::printf("trajectory dx/dd: %d steps after the settling, central differences of whole rollouts\n", t.timing.total_steps());
  std::fflush(stdout);
  auto checks = check_design_trajectory_sensitivities(model, t);
  if (!checks) return report_error(kName, checks.error());
  const CableDesign design = cable_design(*model);
  std::printf("%-28s  %12s  %12s  %12s\n", "design parameter", "dx/dd error", "dCOM/dd", "dGamma/dd");
  for (const DesignTrajectoryCheck& c : *checks) {
    std::printf("%-28s  %12.3e  %12.3e  %12.3e\n", c.column < 0 ? "random direction" : design.parameter_name(c.column).c_str(),
                c.state_error, c.com_error, c.gamma_error);
    worst = std::max({worst, c.state_error, c.com_error, c.gamma_error});
  }
  const double tol = 1e-4;
  std::printf("design: worst relative error %.3e (tolerance %.0e): %s (%.1f s)\n", worst, tol, worst <= tol ? "PASS" : "FAIL",
              sw.seconds());
  return worst <= tol ? kExitOk : report_error(kName, "design derivatives disagree with finite differences", kExitFailed);
}

// dx/dz of whole rollouts against fourth-order finite differences (every parameter)
int check_trajectory(const std::shared_ptr<const Model>& model, const CheckOptions& o) {
  TrajectoryCheckOptions t;
  t.timing = {o.prep, o.cycle, 4};
  t.symmetric = o.symmetric;
  t.seed = o.seed;
  std::printf("\ntrajectory sensitivities dx/dz: %d steps (%d prep + 2 x %d), %s, fourth-order central differences\n",
              t.timing.total_steps(), o.prep, o.cycle, o.symmetric ? "symmetric" : "asymmetric");
  std::fflush(stdout);
  const Stopwatch sw;
  auto checks = check_trajectory_sensitivities(model, t);
  if (!checks) return report_error(kName, checks.error());
  const ControlParameterization param(*model, t.timing, t.symmetric);
  double worst = 0;
  std::printf("%-28s  %12s  %12s\n", "parameter", "dx/dz error", "dCOM/dz error");
  for (const auto& c : *checks) {
    std::printf("%-28s  %12.3e  %12.3e\n", param.parameter_name(c.parameter).c_str(), c.state_error, c.com_error);
    worst = std::max({worst, c.state_error, c.com_error});
  }
  const double tol = 1e-5;
  std::printf("worst relative error %.3e (tolerance %.0e): %s (%.1f s)\n", worst, tol, worst <= tol ? "PASS" : "FAIL",
              sw.seconds());
  return worst <= tol ? kExitOk : report_error(kName, "trajectory sensitivities disagree with finite differences", kExitFailed);
}

int run_check(const CheckOptions& o) {
  Result<RobotSpec> spec = load_robot(o.robot);
  if (!spec) return report_error(kName, spec.error());
  auto model = compile_model(*spec);
  if (!model)
    return report_error(kName, Error{model.error().code, o.robot + ": " + model.error().message +
                                                             " (fix the robot file, then try again)"});
  std::printf("robot '%s': %d nodes, %d tets, %d cables, %d motors; seed %u, up to %d columns per check\n",
              (*model)->name.c_str(), (*model)->num_nodes(), static_cast<int>((*model)->mesh.tets.rows()),
              static_cast<int>((*model)->cables.size()), (*model)->num_motors(), o.seed, o.columns);
  std::fflush(stdout);

  DerivativeCheckOptions opt;
  opt.seed = o.seed;
  opt.max_columns = o.columns;
  const Stopwatch t;
  const std::vector<DerivativeCheck> checks = check_all_derivatives(**model, opt);

  size_t width = 4;
  for (const DerivativeCheck& c : checks) width = std::max(width, c.term.size());
  std::printf("%-*s  %12s  %10s  %s\n", static_cast<int>(width), "term", "rel. error", "tolerance", "result");
  int failed = 0;
  for (const DerivativeCheck& c : checks) {
    std::printf("%-*s  %12.3e  %10.1e  %s\n", static_cast<int>(width), c.term.c_str(), c.error, c.tolerance,
                c.passed() ? "PASS" : "FAIL");
    if (!c.passed()) ++failed;
  }
  std::printf("%d of %d checks passed (%.2f s)\n", static_cast<int>(checks.size()) - failed,
              static_cast<int>(checks.size()), t.seconds());
  if (checks.empty()) return report_error(kName, "no derivative checks were run for this robot", kExitFailed);
  if (failed > 0)
    return report_error(kName,
                        format("%d derivative check%s failed: an energy's analytic derivative disagrees with finite "
                               "differences (a bug in the engine, or a badly conditioned robot; try another --seed)",
                               failed, failed == 1 ? "" : "s"),
                        kExitFailed);
  if (o.trajectory)
    if (const int rc = check_trajectory(*model, o); rc != kExitOk) return rc;
  if (o.design) return check_design(*model, o);
  return kExitOk;
}

}  // namespace

std::function<int()> attach_check_derivatives(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  app.add_option("ROBOT", o->robot, "robot file (JSON)")->required();
  app.add_option("--columns", o->columns, "Hessian/Jacobian columns sampled per check (all if the robot is smaller)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--seed", o->seed, "seed of the random test state and column sample")->capture_default_str();
  app.add_flag("--trajectory", o->trajectory, "also check the trajectory sensitivities dx/dz of a whole rollout");
  app.add_option("--prep", o->prep, "preparatory steps of that rollout")->capture_default_str()->check(CLI::Range(1, 1000));
  app.add_option("--cycle", o->cycle, "cycle steps of that rollout (it runs two cycles)")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  app.add_flag("--symmetric", o->symmetric, "use the bilateral-symmetry parameterization");
  app.add_flag("--design", o->design,
               "also check the design derivatives of the cable points (the cable energy's mixed derivative and dx/dd of "
               "whole rollouts through the settling)");
  app.add_option("--design-columns", o->design_columns, "design parameters checked on whole rollouts (plus a random direction)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  return [o] { return run_check(*o); };
}

}  // namespace sinew::cli
