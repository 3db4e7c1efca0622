// L) Co-design (sinew_bench --only codesign [--quick] [--design NAME[,NAME...]]): control-only
// optimization against co-design of the cable points (job/codesign_task.hpp) from the same
// start, the one each command-line run makes (`optimize --gait walk` and `optimize --gait
// walk --design cable_points`: gait discovery from the default start, then Gauss-Newton alone
// or jointly over the keyframes and the cable points). The starts: the Tripod and the Puppy with
// every cable point moved 10 mm along the surface (model/cable_design.hpp perturb_cable_points,
// seed 1), and zoo designs that stand at the paper's 30 kPa with their suggested cables
// (sim/design_trial.hpp try_design). Per run: BL/min over cycles 1-2 and, with the cycle played
// four times, 3-4; the largest tilt; the objective; iterations and seconds. The cost of a
// Gauss-Newton iteration with the design variables against one without comes from the same two
// runs: the mean over their Gauss-Newton iterations (L-BFGS ones left out), and the sensitivity
// pass alone (the part that grows with the columns; the trial counts differ between the runs).
// Goals (issue 27, item 4): co-design brings the moved Tripod and Puppy back to their
// shipped-cable speeds (BENCHMARKS.md "Gaits": 6.26 and 8.63 BL/min), every standing zoo design
// walks at least 3 BL/min, co-design at least doubles a poorly routed design's speed, and a
// Gauss-Newton iteration with design variables costs at most 1.5x one without.
// --quick: the Tripod only, discovery's seeds only (no CMA-ES), 2 iterations each.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/atomic_file.hpp"
#include "job/codesign_task.hpp"
#include "job/optimize_task.hpp"
#include "measure.hpp"
#include "mesh/zoo.hpp"
#include "model/cable_design.hpp"
#include "model/compile.hpp"
#include "sim/design_trial.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::bench {
namespace {

using Json = nlohmann::ordered_json;

struct Case {
  std::string name, what;
  RobotSpec spec;                        // the start, cable points already moved
  std::shared_ptr<const TetMesh> mesh;
  std::string source_path, source_bytes;
  double shipped_speed = -1;             // [BL/min] the shipped cables' (BENCHMARKS.md), < 0: none
  int design_parameters = 0;
};

struct RunFigures {
  bool ok = false;
  std::string error;
  double speed = 0, speed_12 = 0, speed_34 = 0, tilt = 0, objective = 0;
  int iterations = 0;
  int gn_iterations = 0;                 // of which Gauss-Newton (the others L-BFGS)
  double seconds = 0, discovery_seconds = 0;
  double gn_iteration_seconds = 0;       // mean over the Gauss-Newton iterations
  double sensitivity_seconds = 0;        // mean sensitivity pass of those
  double trials = 0;                     // mean trial rollouts a Gauss-Newton iteration
  std::string stop, verdict;
  double max_point_move_mm = 0;          // co-design: the largest move of any accepted step
  int rebound = 0;
};

void gn_means(const std::vector<IterationReport>& its, RunFigures& f) {
  double s = 0, sens = 0, trials = 0;
  int n = 0;
  for (const IterationReport& it : its) {
    if (it.iteration == 0 || it.quasi_newton) continue;
    s += it.seconds, sens += it.sensitivity_seconds, trials += it.line_search_trials, ++n;
  }
  f.gn_iterations = n;
  if (n) f.gn_iteration_seconds = s / n, f.sensitivity_seconds = sens / n, f.trials = trials / n;
}

void fill(const ResultRecord& rec, const OptimizationResult& res, RunFigures& f) {
  f.ok = true;
  f.speed = rec.speed_body_lengths_per_min;
  f.speed_12 = rec.speed_cycles_1_2;
  f.speed_34 = rec.speed_cycles_3_4;
  f.tilt = rec.max_tilt_deg;
  f.objective = rec.objective;
  f.iterations = res.iterations.empty() ? 0 : res.iterations.back().iteration;
  f.seconds = res.total_seconds;
  f.discovery_seconds = res.discovery ? res.discovery->seconds : 0;
  f.stop = res.stop_message();
  f.verdict = rec.verdict;
  gn_means(res.iterations, f);
}

OptimizeTaskRequest request_for(const Case& c, const GaitSettings& gait) {
  OptimizeTaskRequest r;
  r.spec = c.spec;
  r.mesh = c.mesh;
  r.gait = gait;
  r.threads = 2;
  r.source = {c.source_path, c.source_bytes};
  return r;
}

RunFigures run_control_only(const Case& c, const GaitSettings& gait) {
  RunFigures f;
  const auto t0 = Clock::now();
  auto out = run_optimize_task(request_for(c, gait), {});
  if (!out) {
    f.error = out.error().message;
    return f;
  }
  fill(out->record, out->result, f);
  f.seconds = seconds_since(t0);
  return f;
}

RunFigures run_codesign_run(const Case& c, const GaitSettings& gait) {
  RunFigures f;
  const auto t0 = Clock::now();
  CodesignTaskSink sink;
  sink.iteration = [&](const CodesignIteration& it) {
    if (it.iteration == 0) return;
    std::printf("      %s\n", codesign_progress_text(it, gait.iterations).c_str());
    std::fflush(stdout);
  };
  auto out = run_codesign_task(request_for(c, gait), CodesignOptions{}, sink);
  if (!out) {
    f.error = out.error().message;
    return f;
  }
  fill(out->record, out->result, f);
  f.seconds = seconds_since(t0);
  for (const CodesignIteration& it : out->codesign.iterations) {
    f.max_point_move_mm = std::max(f.max_point_move_mm, it.max_point_move * 1e3);
    f.rebound += it.rebound;
  }
  return f;
}

Json to_json(const RunFigures& f) {
  if (!f.ok) return Json{{"error", f.error}};
  return Json{{"speed_body_lengths_per_min", f.speed},
              {"speed_cycles_1_2", f.speed_12},
              {"speed_cycles_3_4", f.speed_34},
              {"max_tilt_deg", f.tilt},
              {"objective", f.objective},
              {"iterations", f.iterations},
              {"gauss_newton_iterations", f.gn_iterations},
              {"seconds", f.seconds},
              {"discovery_seconds", f.discovery_seconds},
              {"gauss_newton_iteration_seconds", f.gn_iteration_seconds},
              {"sensitivity_seconds", f.sensitivity_seconds},
              {"trials_per_iteration", f.trials},
              {"stop", f.stop},
              {"verdict", f.verdict}};
}

// a shipped robot with its cable points moved `mm` along the surface
std::optional<Case> moved_robot(const std::string& robots_dir, const std::string& file, double mm, unsigned seed,
                                double shipped_speed, std::string& error) {
  const std::string path = (std::filesystem::path(robots_dir) / file).string();
  auto text = read_file(path);
  if (!text) return error = text.error().message, std::nullopt;
  auto spec = load_robot(path);
  if (!spec) return error = spec.error().message, std::nullopt;
  auto mesh = load_body_mesh(*spec);
  if (!mesh) return error = mesh.error().message, std::nullopt;
  auto model = compile_model(*spec, *mesh);
  if (!model) return error = model.error().message, std::nullopt;
  Case c;
  c.name = std::filesystem::path(file).stem().string();
  char what[160];
  std::snprintf(what, sizeof what, "%s, every cable point moved %.0f mm along the surface (seed %u)", file.c_str(), mm, seed);
  c.what = what;
  c.spec = perturb_cable_points(*spec, **model, mm * 1e-3, seed);
  c.spec.base_dir = spec->base_dir;
  c.mesh = std::make_shared<const TetMesh>(std::move(*mesh));
  c.source_path = path;
  c.source_bytes = *text;
  c.shipped_speed = shipped_speed;
  return c;
}

// a zoo design as a designer makes it, if it stands (as it is, or with the check's advice applied once)
std::optional<Case> zoo_case(const ZooDesign& z, std::string& error) {
  auto t = try_design(z.name, zoo_surface(z), DesignTrialOptions{});
  if (!t) return error = t.error().message, std::nullopt;
  if (!t->rig_error.empty()) return error = "no cables suggested: " + t->rig_error, std::nullopt;
  RobotSpec spec = t->spec;
  std::string how = "stands at 30 kPa";
  if (t->check.verdict != Stance::kStands) {
    if (!t->advice_applied || t->verdict_after != Stance::kStands)
      return error = "does not stand (" + t->check.description + ")", std::nullopt;
    auto fixed = apply_stand_advice(t->spec, t->check.advice);
    if (!fixed) return error = fixed.error().message, std::nullopt;
    spec = *fixed;
    how = "stands with the check's advice";
  }
  if (!spec.gaits.count("walk")) return error = "no walk gait", std::nullopt;
  Case c;
  c.name = z.name;
  c.what = z.description + ", " + std::to_string(t->nodes) + " nodes, suggested cables (" + std::to_string(t->cables) +
           "), " + how;
  c.spec = spec;
  c.mesh = std::make_shared<const TetMesh>(t->mesh);
  c.source_path = z.name;
  c.source_bytes = robot_to_json(spec);
  return c;
}

}  // namespace

bool run_codesign_bench(const std::string& robots_dir, bool quick, const std::string& only_list, Json* out) {
  // --design: one name or a comma-separated list
  std::vector<std::string> only;
  for (size_t a = 0; a < only_list.size();) {
    const size_t b = std::min(only_list.find(',', a), only_list.size());
    if (b > a) only.push_back(only_list.substr(a, b - a));
    a = b + 1;
  }
  auto asked = [&](const std::string& name) { return std::find(only.begin(), only.end(), name) != only.end(); };
  std::printf("\nL) co-design of the cable points against control-only optimization, from the same start%s\n",
              quick ? " (--quick: the Tripod, discovery's seeds only, 2 iterations each)" : "");
  std::fflush(stdout);
  // the starts
  std::vector<Case> cases;
  bool ok = true;
  Json rows = Json::array();
  struct Robot {
    const char* file;
    double shipped;
  };
  for (const Robot& r : {Robot{"tripod.json", 6.26}, Robot{"puppy.json", 8.63}}) {
    const std::string name = std::filesystem::path(r.file).stem().string();
    if (quick && name != "tripod") continue;
    if (!only.empty() && !asked(name)) continue;
    std::string error;
    auto c = moved_robot(robots_dir, r.file, 10.0, 1, r.shipped, error);
    if (!c) {
      std::printf("  %s: %s\n", r.file, error.c_str());
      rows.push_back({{"case", name}, {"error", error}});
      ok = false;
      continue;
    }
    cases.push_back(std::move(*c));
  }
  // the zoo designs that stand at 30 kPa (BENCHMARKS.md, the zoo), or the one asked for
  const std::vector<std::string> standing = {"quadruped-short", "quadruped-wide", "quadruped-thick-legs"};
  if (!quick)
    for (const ZooDesign& z : zoo_designs()) {
      if (only.empty() ? std::find(standing.begin(), standing.end(), z.name) == standing.end() : !asked(z.name)) continue;
      std::printf("  %s: meshing, rigging, checking ...\n", z.name.c_str());
      std::fflush(stdout);
      std::string error;
      auto c = zoo_case(z, error);
      if (!c) {
        std::printf("  %s: %s\n", z.name.c_str(), error.c_str());
        rows.push_back({{"case", z.name}, {"error", error}});
        continue;  // a design that does not stand is no failure of co-design
      }
      cases.push_back(std::move(*c));
    }
  if (cases.empty() && !only.empty()) {
    std::printf("  no case named '%s' (tripod, puppy, or a zoo design)\n", only_list.c_str());
    return false;
  }

  struct Row {
    std::string name;
    double shipped = -1;
    int design_parameters = 0;
    RunFigures control, codesign;
  };
  std::vector<Row> table;
  for (Case& c : cases) {
    GaitSettings gait = c.spec.gaits.at("walk");
    if (quick) {
      gait.iterations = 2;
      gait.search_generations = 0;
    }
    {
      auto m = compile_model(c.spec, *c.mesh);
      if (m) c.design_parameters = cable_design(**m).num_parameters();
    }
    std::printf("  %s: %s; gait 'walk', %d iterations at most, %d design parameters\n", c.name.c_str(), c.what.c_str(),
                gait.iterations, c.design_parameters);
    std::printf("    control only ...\n");
    std::fflush(stdout);
    Row r;
    r.name = c.name;
    r.shipped = c.shipped_speed;
    r.design_parameters = c.design_parameters;
    r.control = run_control_only(c, gait);
    if (!r.control.ok) std::printf("    control only failed: %s\n", r.control.error.c_str());
    else
      std::printf("    control only: %.2f BL/min (cycles 3-4 %.2f), tilt %.0f deg, %d iterations, %.1f s\n", r.control.speed,
                  r.control.speed_34, r.control.tilt, r.control.iterations, r.control.seconds);
    std::printf("    co-design ...\n");
    std::fflush(stdout);
    r.codesign = run_codesign_run(c, gait);
    if (!r.codesign.ok) std::printf("    co-design failed: %s\n", r.codesign.error.c_str());
    else
      std::printf("    co-design: %.2f BL/min (cycles 3-4 %.2f), tilt %.0f deg, %d iterations, %.1f s\n", r.codesign.speed,
                  r.codesign.speed_34, r.codesign.tilt, r.codesign.iterations, r.codesign.seconds);
    std::fflush(stdout);
    if (!r.control.ok || !r.codesign.ok) ok = false;
    Json j;
    j["case"] = c.name;
    j["start"] = c.what;
    j["iterations_at_most"] = gait.iterations;
    j["design_parameters"] = c.design_parameters;
    if (c.shipped_speed >= 0) j["shipped_cables_speed"] = c.shipped_speed;
    j["control_only"] = to_json(r.control);
    j["codesign"] = to_json(r.codesign);
    if (r.codesign.ok) {
      j["codesign"]["max_point_move_mm"] = r.codesign.max_point_move_mm;
      j["codesign"]["rebound"] = r.codesign.rebound;
    }
    if (r.control.ok && r.codesign.ok && r.control.gn_iteration_seconds > 0) {
      j["iteration_cost_ratio"] = r.codesign.gn_iteration_seconds / r.control.gn_iteration_seconds;
      if (r.control.sensitivity_seconds > 0)
        j["sensitivity_cost_ratio"] = r.codesign.sensitivity_seconds / r.control.sensitivity_seconds;
    }
    rows.push_back(j);
    table.push_back(r);
  }

  // the table
  std::printf("\n  %-20s %-12s %9s %9s %6s %10s %5s %8s %9s\n", "case", "run", "BL/min", "cyc 3-4", "tilt", "objective",
              "its", "seconds", "(discov.)");
  for (const Row& r : table)
    for (int k = 0; k < 2; ++k) {
      const RunFigures& f = k == 0 ? r.control : r.codesign;
      const char* run = k == 0 ? "control only" : "co-design";
      if (!f.ok) {
        std::printf("  %-20s %-12s failed: %s\n", r.name.c_str(), run, f.error.c_str());
        continue;
      }
      std::printf("  %-20s %-12s %9.2f %9.2f %6.1f %10.4g %5d %8.1f %9.1f\n", r.name.c_str(), run, f.speed, f.speed_34,
                  f.tilt, f.objective, f.iterations, f.seconds, f.discovery_seconds);
    }
  std::printf("\n  cost of a Gauss-Newton iteration (means over each run's Gauss-Newton iterations; their trial counts "
              "differ, so the rest of an iteration is also given per trial rollout)\n");
  std::printf("  %-20s %6s %18s %18s %8s %16s %16s %8s %14s %14s\n", "case", "design", "control s/it (tr.)",
              "co-design s/it (tr.)", "ratio", "control sens. s", "co-design sens.", "ratio", "control s/trial",
              "co-design s/tr.");
  for (const Row& r : table) {
    if (!r.control.ok || !r.codesign.ok || r.control.gn_iterations == 0 || r.codesign.gn_iterations == 0) continue;
    const double ratio = r.codesign.gn_iteration_seconds / r.control.gn_iteration_seconds;
    const double sratio = r.control.sensitivity_seconds > 0 ? r.codesign.sensitivity_seconds / r.control.sensitivity_seconds : 0;
    auto per_trial = [](const RunFigures& f) {
      return f.trials > 0 ? (f.gn_iteration_seconds - f.sensitivity_seconds) / f.trials : 0.0;
    };
    std::printf("  %-20s %6d %11.2f (%4.1f) %12.2f (%4.1f) %7.2fx %16.2f %16.2f %7.2fx %14.2f %14.2f\n", r.name.c_str(),
                r.design_parameters, r.control.gn_iteration_seconds, r.control.trials, r.codesign.gn_iteration_seconds,
                r.codesign.trials, ratio, r.control.sensitivity_seconds, r.codesign.sensitivity_seconds, sratio,
                per_trial(r.control), per_trial(r.codesign));
  }
  // the goals, met or missed
  std::printf("\n  goals (issue 27, item 4):\n");
  for (const Row& r : table) {
    if (!r.control.ok || !r.codesign.ok) continue;
    if (r.shipped >= 0)
      std::printf("  %-20s co-design %.2f BL/min against the shipped cables' %.2f: %s\n", r.name.c_str(), r.codesign.speed,
                  r.shipped, r.codesign.speed >= r.shipped ? "met" : "missed");
    else
      std::printf("  %-20s walks at least 3 BL/min: control only %.2f %s, co-design %.2f %s\n", r.name.c_str(),
                  r.control.speed, r.control.speed >= 3 ? "met" : "missed", r.codesign.speed,
                  r.codesign.speed >= 3 ? "met" : "missed");
    std::printf("  %-20s co-design against control only: %.2fx the speed%s\n", "", 
                r.control.speed > 0 ? r.codesign.speed / r.control.speed : 0.0,
                r.control.speed > 0 && r.codesign.speed >= 2 * r.control.speed ? " (doubled)" : "");
    if (r.control.gn_iterations > 0 && r.codesign.gn_iterations > 0) {
      const double ratio = r.codesign.gn_iteration_seconds / r.control.gn_iteration_seconds;
      std::printf("  %-20s an iteration with design variables %.2fx one without (at most 1.5x): %s\n", "", ratio,
                  ratio <= 1.5 ? "met" : "missed");
    }
  }
  if (out) *out = rows;
  return ok;
}

}  // namespace sinew::bench
