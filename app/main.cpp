// sinew: the entry point. `sinew --headless <command> ...` runs one of the
// commands in kCommands below; without --headless sinew opens the graphical
// editor (ui/), on the robot given or the last project. To add a command: write app/cmd_<name>.cpp
// with an attach function (see cli_common.hpp) and add a row to kCommands.
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "common/blas_threads.hpp"
#ifdef SINEW_HAVE_EDITOR
#include "ui/app_window.hpp"
#endif

#ifndef SINEW_VERSION
#define SINEW_VERSION "unknown"
#endif

namespace sinew::cli {
namespace {

const Command kCommands[] = {
    {"simulate", "simulate a robot under motor controls and write its trajectory", attach_simulate},
    {"mesh", "import a surface mesh, tetrahedralize it and write a tet mesh or a robot file skeleton", attach_mesh},
    {"check", "does the robot stand: settle it, say what it does (stands, squashes, tips, falls, slides) and what makes it stand",
     attach_check},
    {"rig", "suggest cables: find the feet and legs, a front and a back cable a leg, a motor each, mirror partners",
     attach_rig},
    {"check-derivatives", "check every energy derivative of a robot against finite differences",
     attach_check_derivatives},
    {"optimize", "optimize a gait (Gauss-Newton on trajectory sensitivities) and write the result", attach_optimize},
    {"plot", "draw a result: COM path against its target (top view), motor signals, objective", attach_plot},
    {"play", "play a result on the robot's RoboClaw motor controllers (or a dry run)", attach_play},
    {"motors", "list the motor controllers on a serial port: firmware and encoders", attach_motors},
    {"calibrate", "fit material, damping and friction so the simulated markers follow a tracked trajectory",
     attach_calibrate},
    {"sweep", "run a sweep (tasks over varied robot fields) as local processes, or write / submit it as a Slurm job array",
     attach_sweep},
    {"sweep-task", "run one task of a sweep folder (what each local process and Slurm array task runs)", attach_sweep_task},
    {"sweep-status", "what is done, failed, running and queued in a sweep folder", attach_sweep_status},
    {"sweep-collect", "write a sweep folder's table.csv (a row per task) and plots of its figures", attach_sweep_collect},
    {"reference", "print the robot file's reference (every field, its unit, range and default)", attach_reference},
};

std::string command_list() {
  std::string s;
  for (const Command& c : kCommands) {
    if (!s.empty()) s += ", ";
    s += c.name;
  }
  return s;
}

std::string usage_examples() {
  return "Headless commands:\n"
         "  sinew --headless simulate ROBOT.json --out TRAJECTORY.json [--controls FILE] [--steps N] [--vtu DIR] "
         "[--no-settle]\n"
         "  sinew --headless mesh INPUT [--out OUT.vtu|OUT.mesh|OUT.json] [--scale S] [--up y|z|x] [--quality Q] "
         "[--max-volume V] [--keep-surface]\n"
         "  sinew --headless rig ROBOT.json --out RIGGED.json [--per-leg 1|2] [--keep] [--legs-only]\n"
         "  sinew --headless check-derivatives ROBOT.json [--columns N] [--seed S]\n"
         "  sinew --headless optimize ROBOT.json --gait NAME --out RESULT.json [--iterations N] [--warm-start R.json]\n"
         "  sinew --headless plot RESULT.json --out DIR\n"
         "  sinew --headless play RESULT.json --port DEVICE [--baud N] [--cycles N] [--dry-run] [--log PACKETS.csv]\n"
         "  sinew --headless motors --port DEVICE [--robot ROBOT.json]\n"
         "  sinew --headless sweep SWEEP.json --out DIR [--jobs N] [--slurm [--submit] [--partition P] [--time T]]\n"
         "  sinew --headless sweep-task DIR --index I\n"
         "  sinew --headless sweep-status DIR\n"
         "  sinew --headless sweep-collect DIR\n"
         "  sinew --headless reference [--out docs/robot-file.md]\n"
         "Run 'sinew --headless <command> --help' for the options of a command.";
}

// help text: commands are shown the way they are typed, "sinew --headless <command>"
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_usage(const CLI::App* app, std::string name) const override {
    if (app->get_parent() != nullptr) name = "sinew --headless " + app->get_name();
    return CLI::Formatter::make_usage(app, name);
  }
};

struct EditorFlags {
  std::string config_dir, frame_stats, screenshot_dir;
  bool self_test = false;
  std::vector<int> size;
  double max_fps = 60;
};

// the graphical editor's entry point
int run_editor(const std::vector<std::string>& files, const EditorFlags& flags) {
#ifdef SINEW_HAVE_EDITOR
  ui::EditorOptions o;
  if (!files.empty()) o.robot_path = files.front();
  o.config_dir = flags.config_dir;
  o.frame_stats_path = flags.frame_stats;
  o.screenshot_dir = flags.screenshot_dir;
  o.self_test = flags.self_test;
  o.max_fps = flags.max_fps;
  if (flags.size.size() == 2) o.width = flags.size[0], o.height = flags.size[1];
  return ui::run_editor(o);
#else
  (void)flags;
  std::string what = "sinew: this build has no graphical editor (GLFW, OpenGL or imgui were missing: run scripts/setup.sh and rebuild)";
  if (!files.empty()) {
    what += ", so '";
    what += files.front();
    what += "' cannot be opened in it";
  }
  std::fprintf(stderr, "%s.\nUse the headless commands instead.\n%s\n", what.c_str(), usage_examples().c_str());
  return kExitBadInput;
#endif
}

int run(int argc, char** argv) {
  CLI::App app{"Sinew: a design tool for cable-driven soft robots.", "sinew"};
  app.set_version_flag("--version", std::string("sinew ") + SINEW_VERSION, "print the version and exit");
  bool headless = false;
  app.add_flag("--headless", headless, "run a command without the graphical editor");
  std::vector<std::string> files;
  app.add_option("ROBOT", files, "robot file to open in the graphical editor (default: the last project, or the Puppy)");
  EditorFlags editor;
  app.add_option("--config-dir", editor.config_dir, "editor settings, layout, recent files and autosave (default ~/.config/sinew)");
  app.add_option("--frame-stats", editor.frame_stats, "editor: write frame-time statistics (JSON) here on exit");
  app.add_option("--max-fps", editor.max_fps, "editor: frames a second at most, where the display does not throttle (0: no cap)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--screenshot-dir", editor.screenshot_dir, "editor: where F12 screenshots go (default: the current folder)");
  app.add_flag("--self-test", editor.self_test, "editor: open and close every panel, check for GL errors, and quit");
  app.add_option("--size", editor.size, "editor: window width and height in pixels")->expected(2);
  app.formatter(std::make_shared<HelpFormatter>());
  app.footer(usage_examples());
  app.require_subcommand(0, 1);
  // argument errors: what went wrong, and where to read about the options
  app.failure_message([](const CLI::App* main_app, const CLI::Error& e) {
    std::string help = "sinew --help";
    for (const CLI::App* sub : main_app->get_subcommands()) help = "sinew --headless " + sub->get_name() + " --help";
    std::string m = "sinew: error: ";
    m += e.what();
    m += "\nRun '" + help + "' for the usage and the options.\n";
    return m;
  });

  std::vector<std::pair<CLI::App*, std::function<int()>>> commands;
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    sub->footer("");
    commands.emplace_back(sub, c.attach(*sub));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, the version, or the error with a hint
    return code == 0 ? kExitOk : kExitBadInput;
  }

  for (auto& [sub, run_command] : commands) {
    if (!sub->parsed()) continue;
    if (!headless)
      return report_error(sub->get_name(),
                          format("commands run without the editor: add --headless, e.g. 'sinew --headless %s ...'",
                                 sub->get_name().c_str()),
                          kExitBadInput);
    return run_command();
  }
  if (headless) {
    if (files.empty())
      return report_error("--headless", std::string("no command given; the commands are: ") + command_list() + "\n" +
                                            usage_examples(), kExitBadInput);
    return report_error("--headless", "unknown command '" + files.front() + "'; the commands are: " +
                                          command_list() + " (see 'sinew --help')", kExitBadInput);
  }
  if (files.size() > 1)
    return report_error("", std::string("give at most one robot file to open, got ") + std::to_string(files.size()),
                        kExitBadInput);
  return run_editor(files, editor);
}

}  // namespace
}  // namespace sinew::cli

int main(int argc, char** argv) {
  sinew::set_blas_threads(1);  // Sinew parallelizes above the BLAS (see blas_threads.hpp)
  return sinew::cli::run(argc, argv);
}
