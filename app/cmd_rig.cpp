// sinew --headless rig ROBOT.json --out RIGGED.json [--per-leg 1|2] [--keep] [--legs-only] [--no-settle]
// Suggested cables (model/rig.hpp): the feet at rest, the legs above them, a front and a
// back cable a leg with a motor each, mirror partners between left and right legs.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "model/compile.hpp"
#include "model/rig.hpp"
#include "sim/stand_check.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::cli {
namespace {

constexpr const char* kName = "rig";

struct RigCliOptions {
  std::string robot, out;
  int per_leg = 2;
  bool keep = false;
  bool legs_only = false;
  bool no_settle = false;
};

int run_rig(const RigCliOptions& o) {
  if (Status s = check_output_file(o.out, "--out"); !s) return report_error(kName, s.error());
  Result<RobotSpec> spec = load_robot(o.robot);
  if (!spec) return report_error(kName, spec.error());
  const Stopwatch t;
  Result<TetMesh> mesh = load_body_mesh(*spec);
  if (!mesh) return report_error(kName, mesh.error());
  RigOptions ro;
  ro.cables_per_leg = o.per_leg;
  ro.keep_existing = o.keep;
  ro.along_length_without_legs = !o.legs_only;
  Result<RigResult> rigged = suggest_cables(*spec, *mesh, ro);
  if (!rigged) return report_error(kName, rigged.error());
  std::printf("%s", rigged->summary().c_str());
  if (o.per_leg == 1 && !rigged->along_length) std::printf("one cable a leg: on its back face (-x)\n");
  if (!o.keep && !spec->cables.empty())
    std::printf("replaced the file's %zu cables and %zu motors (--keep keeps them)\n", spec->cables.size(),
                spec->motors.size());
  std::printf("rigged in %.2f s\n", t.seconds());

  if (!o.no_settle) {
    // the stand check's verdict, without its advice (sinew --headless check gives that)
    StandCheckOptions so;
    so.advise = false;
    const Stopwatch ts;
    Result<StandReport> stand = check_stand(rigged->spec, *mesh, so);
    if (!stand) return report_error(kName, stand.error());
    std::printf("settled (%.2f s): it %s%s\n", ts.seconds(), stance_word(stand->verdict),
                stand->verdict == Stance::kStands ? "" : ("; " + stand->description +
                                                          " ('sinew --headless check' says what makes it stand)").c_str());
  }

  RobotSpec out = rigged->spec;
  relocate_body_paths(out, spec->base_dir, o.out);
  if (Status s = save_robot(o.out, out); !s) return report_error(kName, s.error().message, kExitFailed);
  std::printf("wrote %s\n", o.out.c_str());
  return kExitOk;
}

}  // namespace

std::function<int()> attach_rig(CLI::App& app) {
  auto o = std::make_shared<RigCliOptions>();
  app.add_option("ROBOT", o->robot, "robot file to rig")->required();
  app.add_option("--out", o->out, "the rigged robot file (its body mesh path is rewritten relative to it)")->required();
  app.add_option("--per-leg", o->per_leg,
                 "cables a leg: 2, one on its front (+x) and one on its back (-x) face; 1, one on its back face")
      ->capture_default_str()
      ->check(CLI::IsMember({1, 2}));
  app.add_flag("--keep", o->keep, "keep the file's cables and motors and add the suggested ones after them "
                                  "(default: replace them)");
  app.add_flag("--legs-only", o->legs_only,
               "a body without legs (one large contact patch) is an error instead of getting cables along its sides");
  app.add_flag("--no-settle", o->no_settle, "do not check that the rigged robot settles");
  return [o] { return run_rig(*o); };
}

}  // namespace sinew::cli
