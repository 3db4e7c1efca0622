// Calibrate: which parameters to fit, the controls that were played, Start / Cancel
// on the job machinery, live plots of the objective and the parameters, the fit
// with its standard errors, and Apply (one undo step).
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <imgui.h>

#include "ui/panels/panel_helpers.hpp"
#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowCalibratePanel(bool* open, Document& doc, Calibration& cal, const Tracking& tracking,
                        const OptimizationSnapshot* shown, FileDialog& dialog, Probe& probe, Log& log) {
  // over the right column (Target path, Optimize), leaving the viewport and the Playback panel free
  if (!begin_panel("Calibrate", open, 0, 20, 350, 547, true)) return end_panel();
  const RobotSpec& spec = doc.spec();
  CalibrationSettings& set = cal.settings;
  const bool busy = cal.busy();
  const std::string here = design_folder(doc);

  // what the camera saw
  section("tracking");
  if (tracking.data) {
    ImGui::TextWrapped("%s", tracking.path.c_str());
    ImGui::Text("%zu markers, %d frames over %.2f s (%s)", tracking.data->markers.size(), tracking.data->frames(),
                tracking.data->frames() ? tracking.data->times.back() - tracking.data->times.front() : 0.0,
                tracking.data->format.c_str());
    if (!tracking.mismatch.empty()) wrapped_colored(kWarn, tracking.mismatch);
  } else {
    ImGui::TextWrapped("No tracking file: File > Open tracking... (a CSV t,marker,x,y,z or OptiTrack Motive's export)");
  }
  if (tipped(ImGui::SmallButton("open tracking..."), "a tracking file of the real robot playing the controls below"))
    dialog.open(FileDialog::Mode::kOpen, FilePurpose::kOpenTracking, "Open tracking", {".csv"}, here);
  probe.item("calibrate.open_tracking");
  ImGui::SameLine();
  ImGui::Text("%zu robot markers", spec.markers.size());

  // what to fit
  section("fit");
  ImGui::BeginDisabled(busy);
  // one parameter a row: its name for people, then its value and unit (never cut off: the
  // value column fits its text, the name column takes the rest and wraps)
  const bool table = ImGui::BeginTable("fit_parameters", 2, ImGuiTableFlags_SizingFixedFit);
  if (table) {
    ImGui::TableSetupColumn("parameter", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("now", ImGuiTableColumnFlags_WidthFixed);
  }
  for (ModelParameter p : all_parameters()) {
    if (table) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
    }
    bool on = std::find(set.fit.begin(), set.fit.end(), p) != set.fit.end();
    char label[160];
    std::snprintf(label, sizeof label, "%s##%s", parameter_title(p), parameter_name(p));
    if (ImGui::Checkbox(label, &on)) {
      set.fit.erase(std::remove(set.fit.begin(), set.fit.end(), p), set.fit.end());
      if (on) {  // kept in the engine's order
        set.fit.push_back(p);
        std::sort(set.fit.begin(), set.fit.end());
      }
    }
    probe.item(std::string("calibrate.fit.") + parameter_name(p));
    tip((std::string("fit ") + parameter_field(spec, p) + " [" + parameter_unit(spec, p) +
         "], now at the value shown (on a log scale, within its bounds)").c_str());
    if (table) {
      ImGui::TableNextColumn();
      ImGui::Text("%.4g %s", parameter_value(spec, p), parameter_unit(spec, p));
    }
  }
  if (table) ImGui::EndTable();

  // what was played
  section("the controls that were played");
  int source = set.controls_from_file ? 1 : 0;
  ImGui::RadioButton("the current result", &source, 0);
  tip("the shown motion's controls (an optimization's best, or an opened result)");
  ImGui::SameLine();
  ImGui::RadioButton("a controls file", &source, 1);
  tip("a result file (its zero-slack u_post, as Play on the robot sends) or a controls CSV/JSON");
  set.controls_from_file = source == 1;
  if (set.controls_from_file) {
    if (ImGui::SmallButton("choose...")) dialog.open(FileDialog::Mode::kOpen, FilePurpose::kOpenControls, "Controls that were played", {".json", ".csv"}, here);
    ImGui::SameLine();
    ImGui::TextWrapped("%s", set.controls_path.empty() ? "(none chosen)" : set.controls_path.c_str());
  }
  {
    auto u = cal.played_controls(doc, shown);
    if (u) ImGui::TextDisabled("%d steps of %zu motors (%.2f s)", static_cast<int>(u->rows()), spec.motors.size(),
                               u->rows() * spec.simulation.time_step);
    else wrapped_colored(kWarn, u.error().message);
  }
  ImGui::Checkbox("align rigidly", &set.align_rigid);
  tip("fit one rigid transform from the tracking frame to the robot's first (when the camera's frame is not the robot's)");
  edit_number("time offset [s]", set.time_offset, 1.0, -100.0, 100.0, "%.3f", "the tracking time at which the controls started");
  edit_int("iterations", set.max_iterations, 1, 100, "Levenberg-Marquardt iterations at most");
  ImGui::EndDisabled();

  ImGui::BeginDisabled(busy || !doc.mesh() || !tracking.data || set.fit.empty());
  if (ImGui::Button("Start")) cal.start(doc, shown, tracking, log);
  probe.item("calibrate.start");
  tip("fit in the background; the design does not change until Apply");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!busy);
  if (ImGui::Button("Cancel")) cal.job.cancel();
  probe.item("calibrate.cancel");
  tip("stop after the current rollout; the best fit so far is kept");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!cal.can_apply(doc));
  if (ImGui::Button("Apply")) cal.apply(doc, log);
  probe.item("calibrate.apply");
  tip("write the fitted values into the design (one undo step); results computed before become stale");
  ImGui::EndDisabled();

  const CalibrationSnapshot& s = *cal.snapshot;
  if (s.state != JobState::kIdle) {
    const ImVec4 col = s.state == JobState::kFailed ? kBad : busy ? ImVec4(0.5f, 0.9f, 1, 1) : kGood;
    wrapped_colored(col, std::string(to_string(s.state)) + ": " + s.message);
    probe.item("calibrate.message");
    if (cal.applied_sequence == s.sequence && s.sequence > 0)
      ImGui::TextColored(kGood, "applied to the design (Ctrl+Z undoes it)");
    else if (s.design_revision != doc.revision())
      wrapped_colored(kWarn, "stale: the design changed since this calibration started; it cannot be applied");
  }
  // live: the objective and every parameter per iteration
  if (!s.iterations.empty()) {
    std::vector<float> err;
    for (const auto& it : s.iterations) err.push_back(static_cast<float>(it.rms_error_m * 1e3));
    ImGui::Text("iteration %d: marker error %.2f mm RMS", s.iterations.back().iteration, s.iterations.back().rms_error_m * 1e3);
    ImGui::PlotLines("##error_plot", err.data(), static_cast<int>(err.size()), 0, nullptr, 0.0f, FLT_MAX,
                     ImVec2(-FLT_MIN, 50));
    probe.item("calibrate.objective_plot");
    for (size_t j = 0; j < s.fit.size(); ++j) {
      std::vector<float> v;
      for (const auto& it : s.iterations)
        if (j < it.values.size()) v.push_back(static_cast<float>(it.values[j]));
      if (v.empty()) continue;
      // the label above its plot, the plot the panel's width: neither is cut off
      const auto param = parameter_from_name(s.names[j]);
      ImGui::Text("%s %.4g", param ? parameter_title(*param) : s.names[j].c_str(), static_cast<double>(v.back()));
      ImGui::PlotLines(("##plot_" + s.names[j]).c_str(), v.data(), static_cast<int>(v.size()), 0, nullptr, FLT_MAX,
                       FLT_MAX, ImVec2(-FLT_MIN, 32));
    }
  }
  if (s.report) {
    const CalibrationReport& r = *s.report;
    section("fit");
    ImGui::Text("marker error %.2f mm RMS before, %.2f mm after (%d observations)", r.rms_error_before_m * 1e3,
                r.rms_error_after_m * 1e3, r.observations);
    if (ImGui::BeginTable("fitted", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
      ImGui::TableSetupColumn("parameter");
      ImGui::TableSetupColumn("from");
      ImGui::TableSetupColumn("fitted");
      ImGui::TableHeadersRow();
      for (const ParameterFit& p : r.parameters) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        const auto param = parameter_from_name(p.name);
        ImGui::TextUnformatted(param ? parameter_title(*param) : p.name.c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%.4g", p.initial);
        ImGui::TableNextColumn();
        if (p.identifiable) ImGui::Text("%.4g +- %.2g %s", p.value, p.std_error, p.unit.c_str());
        else ImGui::TextColored(kWarn, "not identifiable");
        if (!p.note.empty()) tip(p.note.c_str());
      }
      ImGui::EndTable();
    }
    for (const auto& w : r.warnings) wrapped_colored(kWarn, w);
  }
  end_panel();
}

}  // namespace sinew::ui
