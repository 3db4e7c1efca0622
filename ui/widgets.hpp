#pragma once
// Small ImGui helpers shared by the panels: numbers stored in SI units and
// shown in the units of their label, with a tooltip on every parameter.
#include <imgui.h>

namespace sinew::ui {

// a tooltip for the last item
inline void tip(const char* text) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", text);
}

// the same for a button or checkbox whose result is used at once:
// if (tipped(ImGui::Button("Start"), "what it does")) ...
inline bool tipped(bool result, const char* text) {
  tip(text);
  return result;
}

// a titled separator
inline void section(const char* title) {
  ImGui::Spacing();
  ImGui::Separator();
  ImGui::TextDisabled("%s", title);
}

// edits v (SI) shown as v * scale within [lo, hi] (in shown units); true when it changed
inline bool edit_number(const char* label, double& v, double scale, double lo, double hi, const char* format,
                        const char* tooltip) {
  double shown = v * scale;
  const double speed = (hi - lo) / 400.0;
  const bool changed = ImGui::DragScalar(label, ImGuiDataType_Double, &shown, static_cast<float>(speed), &lo, &hi, format,
                                         ImGuiSliderFlags_AlwaysClamp);
  tip(tooltip);
  if (changed) v = shown / scale;
  return changed;
}

inline bool edit_int(const char* label, int& v, int lo, int hi, const char* tooltip) {
  const bool changed = ImGui::DragInt(label, &v, 0.2f, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp);
  tip(tooltip);
  return changed;
}

// the default placement of a panel at 1280 x 800 (the user's layout is kept in imgui.ini)
inline bool begin_panel(const char* name, bool* open, float x, float y, float w, float h, bool from_right = false) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  // right-column panels are placed from the right edge
  const float px = from_right ? display.x - x - w : x;
  ImGui::SetNextWindowPos(ImVec2(px, y), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_FirstUseEver);
  const bool shown = ImGui::Begin(name, open);
  ImGui::PushItemWidth(ImGui::GetWindowWidth() * 0.5f);  // room for the labels and their units
  return shown;
}

inline void end_panel() {
  ImGui::PopItemWidth();
  ImGui::End();
}

}  // namespace sinew::ui
