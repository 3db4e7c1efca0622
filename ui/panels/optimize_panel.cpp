// Optimize: start, cancel, continue (warm start); the objective per iteration,
// the speed, and each motor's control signal, live while the worker runs.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <imgui.h>

#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowOptimizePanel(bool* open, const Document& doc, const Selection& selection, const OptimizationSnapshot& s,
                       const ResultRecord* result, bool busy, bool* show_gait, bool* optimize_cables, bool design_pending,
                       Probe& probe, Commands& commands) {
  if (!begin_panel("Optimize", open, 0, 237, 350, 330, true)) return end_panel();
  ImGui::Text("gait '%s'", selected_gait_name(doc, selection).c_str());
  ImGui::SameLine();
  if (tipped(ImGui::SmallButton("settings..."), "show or hide the gait settings: phases, keyframes, symmetry, weights, iterations")) *show_gait = !*show_gait;
  probe.item("optimize.settings");
  ImGui::BeginDisabled(busy || !doc.mesh());
  ImGui::Checkbox("Optimize the cables too", optimize_cables);
  probe.item("optimize.cables_too");
  tip("co-design: the cable attachment points slide on the body's surface jointly with the motor signals (Gauss-Newton "
      "over both); at the end, accept the new cable points (one undo step) or discard them");
  if (ImGui::Button("Start")) commands.push_back({Command::Kind::kStartOptimization, ""});
  probe.item("optimize.start");
  tip("optimize the motor signals so the COM follows the target path (F5); runs in the background");
  ImGui::SameLine();
  const bool can_continue = s.result && s.design_revision == doc.revision() && !design_pending;
  ImGui::BeginDisabled(!can_continue);
  if (ImGui::Button("Continue")) commands.push_back({Command::Kind::kContinueOptimization, ""});
  probe.item("optimize.continue");
  tip("start again from the current result (warm start)");
  ImGui::EndDisabled();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!busy);
  if (ImGui::Button("Cancel")) commands.push_back({Command::Kind::kCancelOptimization, ""});
  probe.item("optimize.cancel");
  tip("stop after the current time step; the best motion so far is kept (Shift+F5)");
  ImGui::EndDisabled();

  if (s.state != JobState::kIdle) {
    const ImVec4 col = s.state == JobState::kFailed ? ImVec4(1, 0.4f, 0.35f, 1)
                       : busy                       ? ImVec4(0.5f, 0.9f, 1, 1)
                                                    : ImVec4(0.6f, 1, 0.6f, 1);
    // wrapped, never cut off; the log has every failure too
    ImGui::PushStyleColor(ImGuiCol_Text, col);
    ImGui::TextWrapped("%s: %s", to_string(s.state), s.message.c_str());
    ImGui::PopStyleColor();
    probe.item("optimize.message");
    if (s.state == JobState::kFailed) tip("the whole message is in the log too (View > Log, or click the status bar)");
    if (s.design_revision != doc.revision())
      ImGui::TextColored(ImVec4(1, 0.75f, 0.3f, 1),
                         "stale: the design changed since this run started;\nit keeps working on its own copy");
  }
  // a finished co-design: its cables replace the design's, or are dropped
  if (design_pending) {
    section("cables found");
    ImGui::PushTextWrapPos(0);
    ImGui::Text("cable points moved up to %.1f mm; the viewport marks them in green (at rest with an editing tool, "
                "over the design's own in grey)", s.max_point_displacement * 1e3);
    for (const std::string& n : s.design_notes) ImGui::TextDisabled("%s", n.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::Button("Accept")) commands.push_back({Command::Kind::kAcceptDesign, ""});
    probe.item("optimize.accept_design");
    tip("the new cable points (and the motor ranges refitted to them) replace the design's: one undo step");
    ImGui::SameLine();
    if (ImGui::Button("Discard")) commands.push_back({Command::Kind::kDiscardDesign, ""});
    probe.item("optimize.discard_design");
    tip("keep the design's own cables; the run's motion, computed for the new ones, is dropped");
  } else if (s.codesign && busy && !s.design_cables.empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("the viewport shows the cables where the run has moved them, their points in green: up to %.1f mm "
                        "so far", s.max_point_displacement * 1e3);
    ImGui::PopTextWrapPos();
  }
  // the finished run's verdict: does it walk, how fast, which way, and what was tried
  if (result && (s.state == JobState::kFinished || s.state == JobState::kCancelled)) {
    const RunVerdict v = run_verdict(*result);
    section("verdict");
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored(v.walks ? ImVec4(0.55f, 0.9f, 0.55f, 1) : ImVec4(1, 0.7f, 0.35f, 1), "%s", v.headline.c_str());
    probe.item("optimize.verdict");
    tip(v.verdict.c_str());
    ImGui::TextUnformatted(v.heading.c_str());
    ImGui::TextDisabled("%s", v.tried.c_str());
    if (!v.walks && !v.evaluated) ImGui::TextWrapped("%s", v.verdict.c_str());
    ImGui::PopTextWrapPos();
  }
  if (s.iterations.size() > 0) {
    std::vector<float> obj, speed;
    for (const auto& r : s.iterations) obj.push_back(static_cast<float>(std::log10(std::max(r.objective, 1e-300))));
    for (double v : s.speeds) speed.push_back(static_cast<float>(v));
    const auto& last = s.iterations.back();
    ImGui::Text("iteration %d: objective %.4g (COM %.3g, slack %.3g)", last.iteration, last.objective, last.com, last.slack);
    ImGui::PlotLines("log10 objective", obj.data(), static_cast<int>(obj.size()), 0, nullptr, FLT_MAX, FLT_MAX, ImVec2(0, 60));
    probe.item("optimize.objective_plot");
    if (!speed.empty()) {
      ImGui::PlotLines("speed [BL/min]", speed.data(), static_cast<int>(speed.size()), 0, nullptr, FLT_MAX, FLT_MAX, ImVec2(0, 40));
      ImGui::Text("speed %.2f body lengths per minute", s.speeds.back());
    }
    ImGui::TextDisabled("%.2f s per iteration (rollout %.2f s, sensitivities %.2f s)", last.seconds, last.rollout_seconds,
                        last.sensitivity_seconds);
  }
  if (s.controls.size() > 0 && s.model) {
    section("control signals u(t) [mm]");
    for (int m = 0; m < static_cast<int>(s.controls.cols()); ++m) {
      std::vector<float> u(s.controls.rows());
      for (Eigen::Index k = 0; k < s.controls.rows(); ++k) u[k] = static_cast<float>(s.controls(k, m) * 1e3);
      const std::string name = m < s.model->num_motors() ? s.model->motors[m].name : std::to_string(m);
      ImGui::PlotLines(name.c_str(), u.data(), static_cast<int>(u.size()), 0, nullptr, FLT_MAX, FLT_MAX, ImVec2(0, 28));
    }
  }
  end_panel();
}

}  // namespace sinew::ui
