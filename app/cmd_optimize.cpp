// sinew --headless optimize ROBOT.json --gait NAME [--iterations N] [--warm-start RESULT.json] --out RESULT.json
//   [--design cable_points --robot-out NEW.json] [--perturb-points MM --perturb-seed S]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "common/atomic_file.hpp"
#include "job/codesign_task.hpp"
#include "job/optimize_task.hpp"
#include "model/cable_design.hpp"
#include "model/compile.hpp"
#include "opt/codesign.hpp"
#include "opt/optimizer.hpp"
#include "sim/simulator.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::cli {
namespace {

constexpr const char* kName = "optimize";

struct OptimizeOptions {
  std::string robot, gait, out, warm_start;
  int iterations = -1;
  int threads = 2;
  double turn_per_stage_deg = -1;  // < 0: the optimizer's default
  std::string method = "gauss-newton";
  bool verbose = false;
  // co-design (opt/codesign.hpp)
  std::string design, robot_out;
  double perturb_points_mm = 0;
  unsigned perturb_seed = 1;
  double trust_radius_mm = 3;
  double turning_weight = 1e-4;
  bool codesign_option_given = false;  // --trust-radius or --turning-weight was given
  bool perturb_seed_given = false;
};

// the design section of a result file: the start and the design found, cable by cable
nlohmann::json design_json(const std::vector<CableDesignReport>& cables) {
  nlohmann::json out = nlohmann::json::array();
  for (const CableDesignReport& c : cables) {
    nlohmann::json pts = nlohmann::json::array();
    for (const Eigen::Vector3d& p : c.points) pts.push_back({p.x(), p.y(), p.z()});
    nlohmann::json j = {{"name", c.name},           {"points", pts},
                        {"rest_length_m", c.length}, {"turning_deg", c.turning_deg},
                        {"min_spacing_m", c.min_spacing}, {"leaves_surface_by_m", c.departure.distance}};
    if (c.departure.segment >= 0) j["leaves_surface_at_segment"] = c.departure.segment;
    out.push_back(j);
  }
  return out;
}

void print_design(const char* label, const std::vector<CableDesignReport>& cables) {
  for (const CableDesignReport& c : cables)
    std::printf("  %s cable %s: %zu points, rest length %.1f mm, turning %.0f deg, closest points %.1f mm apart, "
                "leaves the surface by %.1f mm%s\n",
                label, c.name.c_str(), c.points.size(), c.length * 1e3, c.turning_deg, c.min_spacing * 1e3,
                c.departure.distance * 1e3, c.departure.segment >= 0 ? (" (segment " + std::to_string(c.departure.segment) + ")").c_str() : "");
}

// --design cable_points: gait discovery (as the control-only run), then Gauss-Newton over the
// keyframes and the cable points jointly (job/codesign_task.hpp)
int run_codesign(const OptimizeOptions& o, const RobotSpec& spec, const TetMesh& mesh, const GaitSettings& gait,
                 const std::string& text) {
  const Stopwatch sw;
  OptimizeTaskRequest req;
  req.spec = spec;
  req.mesh = std::make_shared<const TetMesh>(mesh);
  req.gait = gait;
  req.threads = o.threads;
  req.source = ResultSource{o.robot, text};
  if (!o.warm_start.empty()) {
    if (Status st = load_warm_start(o.warm_start, req); !st) return report_error(kName, st.error());
    std::printf("warm start from %s\n", o.warm_start.c_str());
  }
  CodesignOptions co;
  co.trust_radius = o.trust_radius_mm * 1e-3;
  co.turning_weight = o.turning_weight;
  CodesignTaskSink sink;
  sink.discovery = [](const DiscoveryProgress& p) {
    std::printf("%s\n", discovery_progress_text(p).c_str());
    std::fflush(stdout);
  };
  sink.iteration = [&](const CodesignIteration& it) {
    std::printf("%s\n", codesign_progress_text(it, gait.iterations).c_str());
    std::fflush(stdout);
  };
  auto task = run_codesign_task(req, co, sink);
  if (!task) {
    const Error& e = task.error();
    return report_error(kName, Error{e.code, (o.warm_start.empty() ? o.robot : "--warm-start " + o.warm_start) + ": " + e.message});
  }
  const CodesignResult* res = &task->codesign;
  const ResultRecord& rec = task->record;
  std::string csv_path;
  if (auto st = save_optimization_result(o.out, rec, &csv_path); !st) return report_error(kName, st.error());
  // the design: where it started and what it found, in the same file
  auto written = read_file(o.out);
  if (!written) return report_error(kName, written.error());
  nlohmann::json j = nlohmann::json::parse(*written, nullptr, false);
  if (j.is_object()) {
    j["design"] = {{"variables", o.design},
                   {"start", design_json(res->start_design)},
                   {"found", design_json(res->found_design)},
                   {"regularizer", res->regularizer},
                   {"notes", res->notes}};
    if (auto st = write_file_atomic(o.out, j.dump(2) + "\n"); !st) return report_error(kName, st.error());
  }
  if (!o.robot_out.empty()) {
    RobotSpec out = res->found_spec;
    relocate_body_paths(out, spec.base_dir, o.robot_out);
    if (auto st = save_robot(o.robot_out, out); !st) return report_error(kName, st.error());
  }
  const int its = static_cast<int>(res->iterations.size()) - 1;
  std::printf("\nco-design done after %d iteration%s (%s)\n", its, its == 1 ? "" : "s", res->stop.c_str());
  std::printf("  objective %.5e (%s), regularizer %.3e\n", res->objective.total, objective_terms_text(res->objective.terms).c_str(),
              res->regularizer);
  std::printf("  speed over the cyclic phase: %.2f body lengths per minute (%.1f mm/s)\n", rec.speed_body_lengths_per_min,
              rec.speed_body_lengths_per_min * rec.body_length / 60 * 1e3);
  std::printf("  with the cycle played four times: cycles 1-2 %.2f, cycles 3-4 %.2f body lengths per minute; largest tilt %.0f deg\n",
              rec.speed_cycles_1_2, rec.speed_cycles_3_4, rec.max_tilt_deg);
  print_design("start", res->start_design);
  print_design("found", res->found_design);
  for (const std::string& n : res->notes) std::printf("  %s\n", n.c_str());
  std::printf("  %s\n", rec.verdict.c_str());
  std::printf("  seconds per iteration %.2f (sensitivity pass %.2f), total %.1f s\n", res->mean_iteration_seconds,
              res->mean_sensitivity_seconds, sw.seconds());
  std::printf("  wrote %s and %s%s\n", o.out.c_str(), csv_path.c_str(), o.robot_out.empty() ? "" : (" and " + o.robot_out).c_str());
  return kExitOk;
}

int run_optimize(const OptimizeOptions& o) {
  auto text = read_file(o.robot);
  if (!text) return report_error(kName, text.error());
  Result<RobotSpec> spec = load_robot(o.robot);
  if (!spec) return report_error(kName, spec.error());
  const auto& gaits = spec->gaits;
  if (!gaits.count(o.gait)) {
    std::string names;
    for (const auto& [n, g] : gaits) names += (names.empty() ? "" : ", ") + n;
    return report_error(kName, Error::invalid(o.robot + " has no gait named '" + o.gait + "' (it has: " +
                                              (names.empty() ? "none" : names) + ")"));
  }
  GaitSettings gait = gaits.at(o.gait);
  if (o.iterations >= 0) gait.iterations = o.iterations;
  if (auto st = check_output_file(o.out, "--out"); !st) return report_error(kName, st.error());
  // the design variables, checked before anything is loaded
  for (size_t a = 0; a <= o.design.size() && !o.design.empty();) {
    const size_t b = std::min(o.design.find(',', a), o.design.size());
    const std::string v = o.design.substr(a, b - a);
    a = b + 1;
    if (v == "cable_points") continue;
    if (v == "spool_radius" || v == "motor_range")
      return report_error(kName, Error::invalid("--design " + v + ": only cable_points can be designed so far "
                                                "(spool_radius and motor_range are not design variables yet)"));
    return report_error(kName, Error::invalid("--design: '" + v + "' is not a design variable; give cable_points"));
  }
  if (o.codesign_option_given && o.design.empty())
    return report_error(kName, Error::invalid("--trust-radius and --turning-weight shape a co-design: give --design cable_points"));
  if (o.perturb_seed_given && o.perturb_points_mm <= 0)
    return report_error(kName, Error::invalid("--perturb-seed seeds --perturb-points: give --perturb-points MM too"));
  if (!o.robot_out.empty() && o.design.empty())
    return report_error(kName, Error::invalid("--robot-out writes the design --design found: give --design cable_points"));
  if (!o.robot_out.empty())
    if (auto st = check_output_file(o.robot_out, "--robot-out"); !st) return report_error(kName, st.error());
  if (o.perturb_points_mm > 0 || !o.design.empty()) {
    auto mesh = load_body_mesh(*spec);
    if (!mesh) return report_error(kName, mesh.error());
    if (o.perturb_points_mm > 0) {  // the same moved start for a control-only and a co-design run
      auto model = compile_model(*spec, *mesh);
      if (!model) return report_error(kName, model.error());
      const std::string base_dir = spec->base_dir;
      *spec = perturb_cable_points(*spec, **model, o.perturb_points_mm * 1e-3, o.perturb_seed);
      spec->base_dir = base_dir;
      std::printf("cable points moved %.1f mm along the surface (seed %u)\n", o.perturb_points_mm, o.perturb_seed);
    }
    if (!o.design.empty()) {
      return run_codesign(o, *spec, *mesh, gait, *text);
    }
  }

  OptimizeTaskRequest req;
  req.spec = *spec;
  req.gait = gait;
  req.threads = o.threads;
  req.method = o.method == "lbfgs" ? OptimizerMethod::kLbfgs : OptimizerMethod::kGaussNewton;
  req.quasi_newton_handover = o.method != "gauss-newton-only";
  if (o.turn_per_stage_deg >= 0) req.turn_per_stage_deg = o.turn_per_stage_deg;
  req.source = ResultSource{o.robot, *text};
  if (!o.warm_start.empty()) {
    if (Status st = load_warm_start(o.warm_start, req); !st) return report_error(kName, st.error());
    std::printf("warm start from %s\n", o.warm_start.c_str());
  }
  std::printf("robot '%s', gait '%s': %d steps (%d prep + 2 x %d), %d keyframes, %s, incline %.1f deg; settling\n",
              spec->name.c_str(), gait.name.c_str(), gait.timing.total_steps(), gait.timing.prep_steps,
              gait.timing.cycle_steps, gait.timing.keyframes, gait.symmetric ? "symmetric" : "asymmetric",
              gait.incline_deg);
  std::fflush(stdout);
  std::shared_ptr<const Model> model;
  OptimizeTaskSink sink;
  sink.prepared = [&](const PreparedOptimization& p) {
    model = p.model;
    std::printf("%d nodes, %d parameters%s\n", model->num_nodes(), p.param->num_parameters(),
                p.problem.settle_note.empty() ? "" : ("; " + p.problem.settle_note).c_str());
    std::fflush(stdout);
  };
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
  if (!out) {
    const Error& e = out.error();
    return report_error(kName, Error{e.code, (o.warm_start.empty() ? o.robot : "--warm-start " + o.warm_start) + ": " + e.message});
  }
  const OptimizationResult* res = &out->result;
  const ResultRecord& rec = out->record;
  if (o.verbose)
    for (const CableModel& c : model->cables)
      std::printf("cable %s: rest length %.1f mm, motor %d (contraction %.1f to %.1f mm)\n", c.name.c_str(),
                  c.assembly_length * 1e3, c.motor, c.motor >= 0 ? model->motors[c.motor].min_contraction * 1e3 : 0.0,
                  c.motor >= 0 ? model->motors[c.motor].max_contraction * 1e3 : 0.0);
  if (o.verbose && res->discovery) {
    std::printf("discovery's structured seeds (score, objective on the screening horizon; speed over its cycles, and its last):\n");
    for (const DiscoveryCandidate& c : res->discovery->seeds)
      std::printf("  %-50s %.4e  %.4e (%s)  %6.2f BL/min, last cycle %6.2f\n", c.origin.c_str(), c.score, c.objective,
                  objective_terms_text(c.terms).c_str(), c.speed, c.speed_last_cycle);
  }
  std::string csv_path;
  if (auto st = save_optimization_result(o.out, rec, &csv_path); !st) return report_error(kName, st.error());

  const int its = static_cast<int>(res->iterations.size()) - 1;
  std::printf("\n%s after %d iteration%s (%s)\n", its > 0 ? "done" : "evaluated", its, its == 1 ? "" : "s",
              res->stop_message().c_str());
  std::printf("  objective %.5e (%s)\n", res->objective.total, objective_terms_text(res->objective.terms).c_str());
  std::printf("  speed over the cyclic phase: %.2f body lengths per minute (%.1f mm/s)\n", rec.speed_body_lengths_per_min,
              rec.speed_body_lengths_per_min * rec.body_length / 60 * 1e3);
  std::printf("  heading change: %.1f deg\n", rec.heading_change_deg);
  if (const auto& c = res->continuation) {
    std::printf("  direct run: objective %.5e, heading change %.1f deg, %.1f s\n", c->direct_objective,
                c->direct_heading_change_deg, c->direct_seconds);
    for (size_t i = 0; i < c->stages.size(); ++i)
      std::printf("  continuation stage %zu (target turning %.0f deg): %d iterations, objective %.5e, heading change "
                  "%.1f deg, %.1f s\n",
                  i + 1, c->stages[i].target_turn_deg, c->stages[i].iterations, c->stages[i].objective,
                  c->stages[i].heading_change_deg, c->stages[i].seconds);
    if (!c->failure.empty()) std::printf("  the continuation stopped: %s\n", c->failure.c_str());
    std::printf("  kept: %s\n", c->kept ? "the continuation's result (lower objective)" : "the direct run's result");
  }
  std::printf("  %s\n", rec.verdict.c_str());
  std::printf("  seconds per iteration %.2f (rollout %.2f, sensitivity pass %.2f), total %.1f s\n",
              res->mean_iteration_seconds, res->mean_rollout_seconds, res->mean_sensitivity_seconds, res->total_seconds);
  std::printf("  wrote %s and %s\n", o.out.c_str(), csv_path.c_str());
  return kExitOk;
}

}  // namespace

std::function<int()> attach_optimize(CLI::App& app) {
  auto o = std::make_shared<OptimizeOptions>();
  app.add_option("robot", o->robot, "robot file (robots/*.json)")->required()->check(CLI::ExistingFile);
  app.add_option("--gait", o->gait, "gait settings by name, from the robot file's \"gaits\"")->required();
  app.add_option("--out", o->out, "result file (JSON; a CSV of the motor trajectories is written beside it)")->required();
  app.add_option("--iterations", o->iterations, "Gauss-Newton iteration cap (default: the gait's; 0 only evaluates)")
      ->check(CLI::Range(0, 10000));
  app.add_option("--warm-start", o->warm_start, "start from the keyframes of an earlier result file")
      ->check(CLI::ExistingFile);
  app.add_option("--threads", o->threads, "sensitivity workers (default 2)")->check(CLI::Range(1, 8));
  app.add_option("--method", o->method,
                 "gauss-newton (forward sensitivities, the paper's method; L-BFGS takes over when it crawls), "
                 "gauss-newton-only (no hand-over) or lbfgs (adjoint gradients)")
      ->check(CLI::IsMember({"gauss-newton", "gauss-newton-only", "lbfgs"}))
      ->capture_default_str();
  app.add_option("--turn-per-stage", o->turn_per_stage_deg,
                 "a target path that turns further is also optimized in stages (gentler turns first) turning at most "
                 "this many degrees more each, after the direct run, keeping the lower objective (default 30; 0: the "
                 "direct run only)")
      ->check(CLI::Range(0.0, 360.0));
  app.add_flag("--verbose", o->verbose, "also list gait discovery's structured seeds as screened");
  app.add_option("--design", o->design,
                 "co-design: also optimize these design variables jointly with the controls (cable_points: the cable "
                 "attachment points slide on the body's surface)")
      ->check(CLI::Validator(
          [](const std::string& v) {
            return v.empty() ? std::string("give the design variables to optimize: cable_points") : std::string();
          },
          "LIST"));
  app.add_option("--robot-out", o->robot_out, "with --design: write the robot with the design found (points by position)");
  app.add_option("--perturb-points", o->perturb_points_mm,
                 "move every cable point this many mm along the surface in a random direction first (measurements)")
      ->check(CLI::Range(0.0, 100.0));
  CLI::Option* seed = app.add_option("--perturb-seed", o->perturb_seed, "seed of --perturb-points")->capture_default_str();
  CLI::Option* trust = app.add_option("--trust-radius", o->trust_radius_mm, "with --design: a point moves at most this many mm per axis per iteration")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 50.0));
  CLI::Option* turning = app.add_option("--turning-weight", o->turning_weight, "with --design: weight of the squared total turning of each cable [1/rad^2]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  return [o, seed, trust, turning] {
    o->perturb_seed_given = seed->count() > 0;
    o->codesign_option_given = trust->count() > 0 || turning->count() > 0;
    return run_optimize(*o);
  };
}

}  // namespace sinew::cli
