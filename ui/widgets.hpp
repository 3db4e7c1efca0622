#pragma once
// Small ImGui helpers shared by the panels: numbers stored in SI units and
// shown in the units of their label, with a tooltip on every parameter.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <imgui.h>

#include "ui/editor_state.hpp"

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

// edits v (SI) shown as v * scale within [lo, hi] (in shown units); true when it changed.
// A text field: one click and type (Enter or a click elsewhere ends it); each typed
// value is applied as it is typed, clamped to the range.
inline bool edit_number(const char* label, double& v, double scale, double lo, double hi, const char* format,
                        const char* tooltip) {
  double shown = v * scale;
  const bool changed = ImGui::InputScalar(label, ImGuiDataType_Double, &shown, nullptr, nullptr, format);
  tip(tooltip);
  if (!changed || !std::isfinite(shown)) return false;
  shown = std::clamp(shown, lo, hi);
  if (shown == v * scale) return false;
  v = shown / scale;
  return true;
}

inline bool edit_int(const char* label, int& v, int lo, int hi, const char* tooltip) {
  int shown = v;
  const bool changed = ImGui::InputScalar(label, ImGuiDataType_S32, &shown, nullptr, nullptr, "%d");
  tip(tooltip);
  if (!changed) return false;
  shown = std::clamp(shown, lo, hi);
  if (shown == v) return false;
  v = shown;
  return true;
}

// a length [m] or a volume [m^3] in the unit that reads best (mm, cm or m)
inline std::string length_text(double metres) {
  char b[48];
  const double a = std::abs(metres);
  if (a >= 1.0) std::snprintf(b, sizeof b, "%.3g m", metres);
  else if (a >= 0.01) std::snprintf(b, sizeof b, "%.3g cm", metres * 100);
  else std::snprintf(b, sizeof b, "%.3g mm", metres * 1000);
  return b;
}
inline std::string volume_text(double cubic_metres) {
  char b[48];
  const double a = std::abs(cubic_metres);
  if (a >= 1e-3) std::snprintf(b, sizeof b, "%.3g L", cubic_metres * 1e3);
  else if (a >= 1e-6) std::snprintf(b, sizeof b, "%.3g cm^3", cubic_metres * 1e6);
  else std::snprintf(b, sizeof b, "%.3g mm^3", cubic_metres * 1e9);
  return b;
}

// the default placement of a panel at 1280 x 800 (the user's layout is kept in imgui.ini)
// (resize: set the size now, whatever the user's layout says)
inline bool begin_panel(const char* name, bool* open, float x, float y, float w, float h, bool from_right = false,
                        bool resize = false) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  // right-column panels are placed from the right edge
  const float px = from_right ? display.x - x - w : x;
  ImGui::SetNextWindowPos(ImVec2(px, y), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(w, h), resize ? ImGuiCond_Always : ImGuiCond_FirstUseEver);
  // opaque: a panel over another (Calibrate over Optimize) must not show the text beneath
  ImGui::SetNextWindowBgAlpha(1.0f);
  const bool shown = ImGui::Begin(name, open);
  ImGui::PushItemWidth(ImGui::GetWindowWidth() * 0.5f);  // room for the labels and their units
  return shown;
}

// The left column: Body, Material, Cables and Motors docked one below the other from the
// menu bar down, each as tall as its content (up to max_height), the last one (fill)
// taking the rest down to the status bar; a collapsed or closed panel gives its room to
// the ones below. begin_column() starts it each frame; its layout (PanelColumn,
// ui/editor_state.hpp) is the editor state's, passed to the column's panels.
inline constexpr float kColumnWidth = 330, kMenuBarHeight = 20, kStatusBarHeight = 24;
inline void begin_column(PanelColumn& column) {
  column = {kMenuBarHeight, ImGui::GetIO().DisplaySize.y - kStatusBarHeight};
}
// the room left below the panels placed so far [px]
inline float column_room(const PanelColumn& column) { return column.bottom - column.y; }
inline bool begin_column_panel(PanelColumn& column, const char* name, bool* open, float max_height, bool fill = false) {
  ImGui::SetNextWindowPos(ImVec2(0, column.y), ImGuiCond_Always);
  ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove;
  if (fill) {
    ImGui::SetNextWindowSize(ImVec2(kColumnWidth, std::max(120.0f, column_room(column))), ImGuiCond_Always);
    flags |= ImGuiWindowFlags_NoResize;
  } else {
    ImGui::SetNextWindowSizeConstraints(ImVec2(kColumnWidth, 40), ImVec2(kColumnWidth, std::max(60.0f, max_height)));
    flags |= ImGuiWindowFlags_AlwaysAutoResize;
  }
  ImGui::SetNextWindowBgAlpha(1.0f);
  const bool shown = ImGui::Begin(name, open, flags);
  column.y = ImGui::GetWindowPos().y + ImGui::GetWindowSize().y + 2;
  ImGui::PushItemWidth(kColumnWidth * 0.5f);  // room for the labels and their units
  return shown;
}

inline void end_panel() {
  ImGui::PopItemWidth();
  ImGui::End();
}

}  // namespace sinew::ui
