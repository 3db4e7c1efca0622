// Playback: scrub and play the shown motion, colour it, export it.
#include <algorithm>
#include <string>
#include <vector>

#include <imgui.h>

#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowPlaybackPanel(bool* open, Document& doc, const Selection& selection, const OptimizationSnapshot* s,
                       bool settling, Playback& playback, ViewOptions& view, FileDialog& dialog, Probe& probe, Log& log,
                       const Tracking& tracking) {
  if (!begin_panel("Playback", open, 0, 569, 350, 207, true)) return end_panel();
  if (!s) {
    ImGui::TextWrapped("No motion yet: start an optimization, File > Open result, or Check stand (Body panel) to see it settle.");
    end_panel();
    return;
  }
  const int frames = static_cast<int>(s->best->states.size());
  const double dt = s->model->time_step;
  if (ImGui::Button(playback.playing ? "Pause" : "Play")) playback.playing = !playback.playing;
  probe.item("playback.play");
  tip("Space");
  ImGui::SameLine();
  tipped(ImGui::Checkbox("loop", &playback.loop), "start the motion again when it ends");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  float sp = static_cast<float>(playback.speed);
  if (ImGui::SliderFloat("speed", &sp, 0.1f, 4.0f, "%.2fx", ImGuiSliderFlags_Logarithmic)) playback.speed = sp;
  tip("playback speed relative to real time");
  ImGui::SetNextItemWidth(-1);
  if (tipped(ImGui::SliderInt("##frame", &playback.frame, 0, frames - 1, "step %d"), "scrub through the motion, one simulation step at a time")) playback.playing = false;
  probe.item("playback.timeline");
  ImGui::Text("t = %.2f s of %.2f s", playback.frame * dt, (frames - 1) * dt);
  if (settling) {
    ImGui::TextColored(ImVec4(0.6f, 0.85f, 1, 1), "showing the settling of Check stand");
    probe.item("playback.settling");
    tip("the robot settling on the ground under its weight with the motors off, as Check stand (Body panel) saw it;\nan optimization's motion replaces it");
  } else if (!s->speeds.empty()) {
    ImGui::Text("gait speed %.2f body lengths per minute", s->speeds.back());
  }
  if (tracking.data) {
    // the tracked markers beside the simulated ones, at this frame
    const int k = std::clamp<int>(playback.frame, 0, frames - 1);
    const MarkerComparison cmp = compare_markers(*s->model, s->best->states[k], k, tracking.data.get());
    if (s->model->markers.empty())
      ImGui::TextColored(ImVec4(1, 0.75f, 0.3f, 1), "this motion has no markers: place them, then simulate again");
    else if (cmp.compared > 0)
      ImGui::TextWrapped("markers: %.2f mm RMS from the tracking (%d of %zu seen)", cmp.rms_m * 1e3, cmp.compared, cmp.simulated.size());
    else
      ImGui::TextColored(ImVec4(1, 0.75f, 0.3f, 1), "no tracked marker at t = %.2f s", k * dt);
    probe.item("playback.marker_error");
    if (!tracking.mismatch.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.75f, 0.3f, 1));
      ImGui::TextWrapped("%s", tracking.mismatch.c_str());
      ImGui::PopStyleColor();
    }
  }
  int c = static_cast<int>(view.coloring);
  static const char* colorings[] = {"plain", "strain"};
  ImGui::SetNextItemWidth(100);
  if (ImGui::Combo("body", &c, colorings, 2)) view.coloring = static_cast<BodyColoring>(c);
  tip("colour the body by Green strain |E| (white: none, red: 15% and more)");
  ImGui::SameLine();
  ImGui::Checkbox("cable tension", &view.color_cables_by_tension);
  tip("taut cables glow brighter with tension; slack cables are pale blue");
  if (s->design_revision != doc.revision()) ImGui::TextColored(ImVec4(1, 0.75f, 0.3f, 1), "computed for an earlier version of the design");
  if (s->result) {
    if (tipped(ImGui::Button("Save result..."), "save the shown result (controls, motion figures, iterations) as JSON")) dialog.open(FileDialog::Mode::kSave, FilePurpose::kSaveResult, "Save result", {".json"}, design_folder(doc), selected_gait_name(doc, selection) + "_result.json");
    probe.item("playback.save_result");
    ImGui::SameLine();
    if (ImGui::Button("CSV...")) dialog.open(FileDialog::Mode::kSave, FilePurpose::kExportCsv, "Export motor trajectories", {".csv"}, design_folder(doc), selected_gait_name(doc, selection) + ".csv");
    tip("motor trajectories u and zero-slack u_post per step");
    ImGui::SameLine();
  }
  if (ImGui::Button("VTU...")) dialog.open(FileDialog::Mode::kFolder, FilePurpose::kExportVtu, "Export motion to folder", {}, design_folder(doc));
  tip("the motion as a ParaView animation (motion.pvd)");
  // (a co-design's keyframes are for the cables it found: not before they are the design's)
  if (s->result && s->design_revision == doc.revision() && s->state == JobState::kFinished && s->design_cables.empty()) {
    if (tipped(ImGui::Button("Use as the gait's initial guess"), "store this result's keyframes in the gait: later optimizations start from them")) {
      GaitSettings g = selected_gait(doc, selection);
      g.initial_keyframes.clear();
      for (int m = 0; m < static_cast<int>(s->result->motor_names.size()); ++m) {
        std::vector<double> kf(s->result->keyframes.cols());
        for (Eigen::Index j = 0; j < s->result->keyframes.cols(); ++j) kf[j] = s->result->keyframes(m, j);
        g.initial_keyframes[s->result->motor_names[m]] = kf;
      }
      if (auto st = doc.set_gait(g, "Initial guess from result"); !st) log.add(st.error().message, true);
    }
    tip("store this result's keyframes in the gait, so the next optimization (and the robot file) starts from it");
  }
  end_panel();
}

}  // namespace sinew::ui
