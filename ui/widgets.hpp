#pragma once
// Small ImGui helpers shared by the panels: numbers stored in SI units and
// shown in the units of their label, with a tooltip on every parameter.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/editor_state.hpp"
#include "ui/number_entry.hpp"
#include "ui/panel_layout.hpp"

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

// what the last number field that clamped or refused a value said, shown beside it as a
// tooltip while it is being typed in and for a few seconds after
struct NumberNote {
  ImGuiID id = 0;
  std::string text;
  double until = 0;  // ImGui::GetTime()
};
inline NumberNote& number_note() {
  static NumberNote note;
  return note;
}

// a number field: the text typed is read as a number ("1e9", "-2.5e-3": parse_number), kept
// in `range` (clamped, or refused beyond an open bound, saying so) and written to `shown`;
// true when it changed. Each value is applied as it is typed.
inline bool input_number(const char* label, double& shown, const NumberRange& range, const char* format,
                         const char* unit = "") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, shown);
  std::string text = buf;
  const ImGuiID id = ImGui::GetID(label);
  const bool edited = ImGui::InputText(label, &text, ImGuiInputTextFlags_CharsScientific | ImGuiInputTextFlags_AutoSelectAll);
  NumberNote& note = number_note();
  bool changed = false;
  if (edited) {
    const NumberEntry e = parse_number(text, range, unit);
    if (e.kind == NumberEntry::Kind::kValue && e.value != shown) shown = e.value, changed = true;
    if (!e.note.empty()) note = {id, e.note, ImGui::GetTime() + 4.0};
    else if (e.kind == NumberEntry::Kind::kValue && note.id == id) note = {};
  }
  return changed;
}
// the note of the number field just drawn, over its own tooltip (call after it)
inline void show_number_note(const char* label) {
  const NumberNote& note = number_note();
  if (note.id != ImGui::GetID(label) || !(ImGui::IsItemActive() || ImGui::GetTime() < note.until)) return;
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.8f, 0.35f, 1));
  ImGui::SetTooltip("%s", note.text.c_str());
  ImGui::PopStyleColor();
}

// edits v (SI) shown as v * scale within [lo, hi] (in shown units); true when it changed.
// A text field: one click and type (Enter or a click elsewhere ends it); each typed
// value is applied as it is typed, clamped to the range (saying so).
inline bool edit_number(const char* label, double& v, double scale, double lo, double hi, const char* format,
                        const char* tooltip) {
  double shown = v * scale;
  NumberRange range;
  range.lo = lo, range.hi = hi;
  const bool changed = input_number(label, shown, range, format);
  tip(tooltip);
  show_number_note(label);
  if (!changed || shown == v * scale) return false;
  v = shown / scale;
  return true;
}

inline bool edit_int(const char* label, int& v, int lo, int hi, const char* tooltip) {
  double shown = v;
  NumberRange range;
  range.lo = lo, range.hi = hi, range.integer = true;
  const bool changed = input_number(label, shown, range, "%.0f");
  tip(tooltip);
  show_number_note(label);
  if (!changed || static_cast<int>(shown) == v) return false;
  v = static_cast<int>(shown);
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

// the panels drawn so far and the window size each was last placed for
inline std::map<std::string, DisplaySize>& panel_display_sizes() {
  static std::map<std::string, DisplaySize> sizes;
  return sizes;
}

// a floating panel: its default place is designed at 1280 x 800 (x from the right edge with
// from_right) and laid out for the window's size (ui/panel_layout.hpp); the user's layout is
// kept in imgui.ini, fitted into the window when it is opened, and the panels go to their
// places for the new size when the window is resized (resize: the size set now, whatever
// the user's layout says)
inline bool begin_panel(const char* name, bool* open, float x, float y, float w, float h, bool from_right = false,
                        bool resize = false) {
  const ImVec2 io_display = ImGui::GetIO().DisplaySize;
  const DisplaySize display{io_display.x, io_display.y};
  const PanelRect place = default_panel_rect({x, y, w, h}, from_right, display);
  auto& sizes = panel_display_sizes();
  const auto last = sizes.find(name);
  const bool first = last == sizes.end();  // first drawn in this session
  const bool resized = !first && !(last->second == display);
  const ImGuiCond cond = resized ? ImGuiCond_Always : ImGuiCond_FirstUseEver;
  ImGui::SetNextWindowPos(ImVec2(place.x, place.y), cond);
  ImGui::SetNextWindowSize(ImVec2(place.w, place.h), resize ? ImGuiCond_Always : cond);
  // opaque: a panel over another (Calibrate over Optimize) must not show the text beneath
  ImGui::SetNextWindowBgAlpha(1.0f);
  const bool shown = ImGui::Begin(name, open);
  if (first) {
    // a layout saved at a larger window: inside this one
    const ImVec2 p = ImGui::GetWindowPos(), s = ImGui::GetWindowSize();
    const PanelRect now{p.x, p.y, s.x, s.y}, fitted = fit_panel(now, display);
    if (!(fitted == now)) {
      ImGui::SetWindowPos(ImVec2(fitted.x, fitted.y));
      ImGui::SetWindowSize(ImVec2(fitted.w, fitted.h));
    }
  }
  sizes[name] = display;
  ImGui::PushItemWidth(ImGui::GetWindowWidth() * 0.5f);  // room for the labels and their units
  return shown;
}

// The left column: Body, Material, Cables and Motors docked one below the other from the
// menu bar down, each as tall as its content (up to max_height), the last one (fill)
// taking the rest down to the status bar; a collapsed or closed panel gives its room to
// the ones below. begin_column() starts it each frame; its layout (PanelColumn,
// ui/editor_state.hpp) is the editor state's, passed to the column's panels.
inline constexpr float kColumnWidth = 330;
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
    // a window shorter than the design's 800 px: the column's panels shorter by as much (they scroll)
    const float room = ImGui::GetIO().DisplaySize.y - kMenuBarHeight - kStatusBarHeight;
    max_height *= std::min(1.0f, room / (kDesignHeight - kMenuBarHeight - kStatusBarHeight));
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
