// sinew --headless plot RESULT.json --out DIR
// Writes DIR/com_top_view.svg (the COM path against its target seen from above,
// like the paper's Fig. 3) and DIR/controls.svg (each motor's contracted length
// over time, like Fig. 5), plus DIR/objective.svg (objective per iteration).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "common/atomic_file.hpp"
#include "io/result_io.hpp"
#include "svg_plot.hpp"


namespace sinew::cli {
namespace {

constexpr const char* kName = "plot";

struct PlotOptions {
  std::string result, out;
};

int run_plot(const PlotOptions& o) {
  auto r = load_result(o.result);
  if (!r) return report_error(kName, r.error());
  if (auto st = ensure_output_folder(o.out, "--out"); !st) return report_error(kName, st.error());
  namespace fs = std::filesystem;

  // top view: x forward (right), z left (up), in centimetres
  PlotSpec top;
  top.title = r->robot_name + " / " + r->gait_name + ": centre of mass seen from above";
  top.x_label = "x [cm]";
  top.y_label = "z [cm]";
  top.equal_axes = true;
  Series sim{"simulated COM", {}, {}, palette(0)}, target{"target COM", {}, {}, "#444", true};
  for (const auto& c : r->com) {
    sim.x.push_back(100 * c.x());
    sim.y.push_back(100 * c.z());
  }
  for (const auto& c : r->target) {
    target.x.push_back(100 * c.x());
    target.y.push_back(100 * c.z());
  }
  top.series = {target, sim};

  PlotSpec controls;
  controls.title = r->robot_name + " / " + r->gait_name + ": motor signals";
  controls.x_label = "time [s]";
  controls.y_label = r->mode == ControlMode::kContraction ? "contracted length u [mm]" : "tension [N]";
  const double scale = r->mode == ControlMode::kContraction ? 1e3 : 1.0;
  for (int m = 0; m < r->controls.cols(); ++m) {
    Series s{r->motor_names[m], {}, {}, palette(m)};
    for (int k = 0; k < r->controls.rows(); ++k) {
      s.x.push_back((k + 1) * r->dt);
      s.y.push_back(scale * r->controls(k, m));
    }
    controls.series.push_back(s);
  }
  // phase boundaries (prep | cycle | cycle) from the gait settings, when present
  if (r->gait) {
    const int prep = r->gait->timing.prep_steps, cycle = r->gait->timing.cycle_steps;
    controls.vertical_markers = {prep * r->dt, (prep + cycle) * r->dt};
  }

  PlotSpec obj;
  obj.title = r->robot_name + " / " + r->gait_name + ": objective per iteration";
  obj.x_label = "Gauss-Newton iteration";
  obj.y_label = "objective";
  Series os{"objective", {}, {}, palette(3)};
  for (const auto& it : r->iterations) {
    os.x.push_back(it.iteration);
    os.y.push_back(it.objective);
  }
  obj.series = {os};

  const std::pair<const char*, PlotSpec*> files[] = {{"com_top_view.svg", &top}, {"controls.svg", &controls},
                                                     {"objective.svg", &obj}};
  for (const auto& [name, spec] : files) {
    const std::string path = (fs::path(o.out) / name).string();
    if (auto st = write_file_atomic(path, render_svg(*spec)); !st) return report_error(kName, st.error());
    std::printf("wrote %s\n", path.c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> attach_plot(CLI::App& app) {
  auto o = std::make_shared<PlotOptions>();
  app.add_option("result", o->result, "optimization result file (from 'optimize')")->required()->check(CLI::ExistingFile);
  app.add_option("--out", o->out, "folder for the SVG figures (created if needed)")->required();
  return [o] { return run_plot(*o); };
}

}  // namespace sinew::cli
