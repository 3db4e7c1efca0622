// sinew --headless calibrate ROBOT.json --tracking TRACK.csv --controls CONTROLS --fit youngs_modulus,friction
//                           --out CAL.json [--apply OUT.json] [--align rigid] [--time-offset S] [--iterations N]
// Fits model parameters so the simulated markers follow a tracked trajectory under the
// controls that were played (calib/calibrate.hpp). Writes CAL.json (self-describing) and
// CAL.svg (the marker error over time, before and after); --apply writes the robot file
// with the fitted values. Nothing else of the robot changes.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "calib/calibrate.hpp"
#include "calib/calibration_file.hpp"
#include "cli_common.hpp"
#include "common/atomic_file.hpp"
#include "job/calibrate_task.hpp"
#include "svg_plot.hpp"

namespace sinew::cli {
namespace {

constexpr const char* kName = "calibrate";

struct CalibrateOptions {
  std::string robot, tracking, controls, fit, out, apply, align = "none";
  double time_offset = 0;
  int iterations = 20;
  int threads = 2;
  bool use_u = false;
};

std::string value_text(double v, const std::string& unit) {
  return format("%.6g%s%s", v, unit.empty() ? "" : " ", unit.c_str());
}

int run_calibrate(const CalibrateOptions& o) {
  Stopwatch clock;
  auto spec = load_robot(o.robot);
  if (!spec) return report_error(kName, spec.error());
  auto fit = parse_parameter_list(o.fit);
  if (!fit) return report_error(kName, fit.error());
  if (auto st = check_output_file(o.out, "--out"); !st) return report_error(kName, st.error());
  if (!o.apply.empty())
    if (auto st = check_output_file(o.apply, "--apply"); !st) return report_error(kName, st.error());
  if (o.align != "none" && o.align != "rigid")
    return report_error(kName, "--align takes 'rigid' or 'none', not '" + o.align + "'", kExitBadInput);
  auto inputs = load_calibration_inputs(*spec, o.tracking, o.controls, o.use_u);
  if (!inputs) return report_error(kName, inputs.error());
  const TrackingData* tracking = &inputs->tracking;
  const Eigen::MatrixXd* u = &inputs->controls;
  const std::shared_ptr<const Model>* model = &inputs->model;
  std::printf("robot '%s': %d nodes, %zu markers; tracking %s (%s): %zu markers, %d frames over %.2f s, %d observations\n",
              spec->name.c_str(), (*model)->num_nodes(), spec->markers.size(), o.tracking.c_str(), tracking->format.c_str(),
              tracking->markers.size(), tracking->frames(), tracking->times.back() - tracking->times.front(),
              tracking->observations());
  std::printf("controls: %s (%d steps, %s)\n", o.controls.c_str(), static_cast<int>(u->rows()),
              inputs->used_post ? "u_post" : "u");
  std::string names;
  for (ModelParameter p : *fit)
    names += format("%s%s = %s", names.empty() ? "" : ", ", parameter_name(p),
                    value_text(parameter_value(*spec, p), parameter_unit(*spec, p)).c_str());
  std::printf("fitting %s\n", names.c_str());

  CalibrationOptions opt;
  opt.fit = *fit;
  opt.align_rigid = o.align == "rigid";
  opt.time_offset = o.time_offset;
  opt.max_iterations = o.iterations;
  opt.threads = o.threads;
  auto rep = calibrate(*spec, inputs->mesh, *u, *tracking, opt, [&](const CalibrationIteration& it) {
    std::printf("%s\n", calibration_progress_text(it, *fit).c_str());
    std::fflush(stdout);
  });
  if (!rep) return report_error(kName, rep.error());
  for (const std::string& w : rep->warnings) std::printf("note: %s\n", w.c_str());
  if (rep->alignment)
    std::printf("aligned the tracking frame rigidly (residual %.2f mm on the first frame)\n", rep->alignment->rms_m * 1e3);
  std::printf("\n%s after %zu iteration%s: rms marker error %.3f mm -> %.3f mm over %d observations\n",
              rep->stop_reason.c_str(), rep->iterations.size() - 1, rep->iterations.size() == 2 ? "" : "s",
              rep->rms_error_before_m * 1e3, rep->rms_error_after_m * 1e3, rep->observations);
  for (const ParameterFit& p : rep->parameters) {
    if (p.identifiable)
      std::printf("  %-18s %s +- %s (from %s)%s%s\n", p.name.c_str(), value_text(p.value, p.unit).c_str(),
                  value_text(p.std_error, p.unit).c_str(), value_text(p.initial, p.unit).c_str(),
                  p.note.empty() ? "" : ": ", p.note.c_str());
    else
      std::printf("  %-18s %s\n", p.name.c_str(), p.note.c_str());
  }
  for (const MarkerError& m : rep->markers)
    std::printf("  marker %-10s %.3f mm -> %.3f mm (%d frames)\n", m.name.c_str(), m.rms_before_m * 1e3, m.rms_after_m * 1e3,
                m.observations);

  if (auto st = write_file_atomic(o.out, calibration_to_json(*rep, o.robot, o.tracking)); !st)
    return report_error(kName, st.error());
  PlotSpec plot;
  plot.title = spec->name + ": marker error over time";
  plot.x_label = "time [s]";
  plot.y_label = "rms marker error [mm]";
  Series before{"before", {}, {}, "#999"}, after{"after", {}, {}, palette(0)};
  for (size_t i = 0; i < rep->frame_times.size(); ++i) {
    before.x.push_back(rep->frame_times[i]);
    before.y.push_back(rep->frame_rms_before_m[i] * 1e3);
    after.x.push_back(rep->frame_times[i]);
    after.y.push_back(rep->frame_rms_after_m[i] * 1e3);
  }
  plot.series = {before, after};
  const std::string svg = std::filesystem::path(o.out).replace_extension(".svg").string();
  if (auto st = write_file_atomic(svg, render_svg(plot)); !st) return report_error(kName, st.error());
  std::printf("wrote %s and %s", o.out.c_str(), svg.c_str());
  if (!o.apply.empty()) {
    RobotSpec applied = apply_calibration(*spec, *rep);
    relocate_body_paths(applied, spec->base_dir, o.apply);  // paths in the copy resolve from where it is written
    if (auto st = save_robot(o.apply, applied); !st) return report_error(kName, st.error());
    std::printf(" and %s (the robot with the fitted values)", o.apply.c_str());
  }
  std::printf("\n%.1f s wall\n", clock.seconds());
  return rep->cancelled ? kExitFailed : kExitOk;
}

}  // namespace

std::function<int()> attach_calibrate(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  app.add_option("ROBOT", o->robot, "robot file, with markers named as in the tracking file")->required();
  app.add_option("--tracking", o->tracking,
                 "tracked markers: CSV with the header t,marker,x,y,z (s, m; x forward, y up), or an OptiTrack Motive "
                 "CSV export")
      ->required();
  app.add_option("--controls", o->controls,
                 "the controls that were played: a result file (its zero-slack u_post, as `play` sends) or a controls "
                 "JSON/CSV file, from the settled rest state at t = 0")
      ->required();
  app.add_option("--fit", o->fit,
                 "parameters to fit, comma separated: youngs_modulus, poisson_ratio, density, motor_mass, friction, "
                 "damping, contact_stiffness, cable_stiffness")
      ->required();
  app.add_option("--out", o->out, "calibration report (JSON; a plot beside it with .svg)")->required();
  app.add_option("--apply", o->apply, "also write the robot file with the fitted values here");
  app.add_option("--align", o->align, "'rigid': fit one rigid transform from the tracking frame to the robot's first");
  app.add_option("--time-offset", o->time_offset, "[s] tracking time of the controls' start (default 0)");
  app.add_option("--iterations", o->iterations, "Levenberg-Marquardt iterations at most (default 20)")->check(CLI::Range(1, 1000));
  app.add_option("--threads", o->threads, "sensitivity workers (default 2)")->check(CLI::Range(1, 8));
  app.add_flag("--use-u", o->use_u, "with a result file: the optimizer's u instead of the zero-slack u_post");
  return [o] { return run_calibrate(*o); };
}

}  // namespace sinew::cli
