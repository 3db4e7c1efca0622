// sinew --headless check ROBOT.json [--json] [--apply OUT.json] [--no-advice]
// Does the robot stand? It settles under gravity with its motors off and the report says
// what it did (stands, squashes, tips, falls, slides), on which feet, with its centre of
// mass against its support, each cable against its motor, and what a rollout costs here.
// A robot that does not stand gets changes to its file that were tried and made it stand;
// --apply writes the robot with them.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "model/compile.hpp"
#include "sim/stand_check.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::cli {
namespace {

constexpr const char* kName = "check";

struct CheckOptions {
  std::string robot;
  bool json = false;
  std::string apply;
  bool advise = true;
  int max_steps = 400;
};

int run_check(const CheckOptions& o) {
  if (!o.apply.empty())
    if (Status s = check_output_file(o.apply, "--apply"); !s) return report_error(kName, s.error());
  Result<RobotSpec> spec = load_robot(o.robot);
  if (!spec) return report_error(kName, spec.error());
  Result<TetMesh> mesh = load_body_mesh(*spec);
  if (!mesh) return report_error(kName, Error{mesh.error().code, o.robot + ": " + mesh.error().message});
  StandCheckOptions so;
  so.advise = o.advise;
  so.max_steps = o.max_steps;
  const Stopwatch t;
  Result<StandReport> report = check_stand(*spec, *mesh, so);
  if (!report) return report_error(kName, report.error());
  if (o.json) {
    Json j = report->to_json();
    j["robot"] = o.robot;
    j["seconds"] = t.seconds();
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s: %s", o.robot.c_str(), report->summary().c_str());
    std::printf("checked in %.1f s\n", t.seconds());
  }
  const bool stands = report->verdict == Stance::kStands;
  if (!o.apply.empty()) {
    if (stands) {
      std::fprintf(stderr, "check: %s stands; --apply wrote nothing\n", o.robot.c_str());
      return kExitOk;
    }
    if (report->advice.empty())
      return report_error(kName, "no change of the robot file was found that makes it stand; --apply wrote nothing", kExitFailed);
    Result<RobotSpec> fixed = apply_stand_advice(*spec, report->advice);
    if (!fixed) return report_error(kName, fixed.error());
    // paths inside the file stay relative to where it is written
    relocate_body_paths(*fixed, spec->base_dir, o.apply);
    if (Status s = save_robot(o.apply, *fixed); !s) return report_error(kName, s.error().message, kExitFailed);
    std::fprintf(stderr, "check: wrote %s with %zu change%s%s\n", o.apply.c_str(), report->advice.size(),
                 report->advice.size() == 1 ? "" : "s",
                 report->advice_verified ? " (tried: with them it stands)" : " (tried: it still does not stand)");
    return report->advice_verified ? kExitOk : kExitFailed;
  }
  return stands ? kExitOk : kExitFailed;
}

}  // namespace

std::function<int()> attach_check(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  app.add_option("ROBOT", o->robot, "robot file (.json)")->required()->check(CLI::ExistingFile);
  app.add_flag("--json", o->json, "print the report as JSON: the verdict, the feet, the cables and each advised change "
                                  "as a robot-file field path and value");
  app.add_option("--apply", o->apply, "write the robot with the advised changes made to this file");
  app.add_flag("!--no-advice", o->advise, "only say what it does (no re-settling to find and try changes)");
  app.add_option("--max-steps", o->max_steps, "settling steps at most")->capture_default_str()->check(CLI::Range(1, 100000));
  return [o] { return run_check(*o); };
}

}  // namespace sinew::cli
