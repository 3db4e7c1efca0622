#include "ui/field_widgets.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <cstring>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/widgets.hpp"

namespace sinew::ui {

ShownUnit shown_unit(const char* si) {
  struct Row {
    const char* si;
    ShownUnit shown;
  };
  static const Row rows[] = {
      {"Pa", {"kPa", 1e-3}}, {"kg", {"g", 1e3}},          {"m", {"mm", 1e3}},
      {"m/s", {"mm/s", 1e3}}, {"s", {"ms", 1e3}},         {"m^3", {"cm^3", 1e6}},
  };
  for (const Row& r : rows)
    if (std::strcmp(si, r.si) == 0) return r.shown;
  return {si, 1.0};
}

NumberRange field_range(const Field& f, double scale) {
  NumberRange r;
  if (f.has_low()) r.lo = f.lo * scale, r.lo_open = f.lo_open;
  if (f.has_high()) r.hi = f.hi * scale, r.hi_open = f.hi_open;
  return r;
}

void field_tip(const Field& f) {
  if (!ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) return;
  std::string text = f.help ? f.help : f.title();
  if (f.has_range()) text += std::string("\nrange ") + f.range_text() + (*f.unit ? std::string(" ") + f.unit : "");
  text += std::string("\nfile key: ") + f.key;
  ImGui::SetTooltip("%s", text.c_str());
}

// a row: the label (and unit) on the left, the widget drawn next in the right half, so that
// the widget is the row's last item (the probe and ImGui's IsItem* see it)
void field_label(const char* id, const Field& f, const char* unit_shown) {
  (void)id;
  ImGui::AlignTextToFramePadding();
  const std::string text = *unit_shown ? std::string(f.title()) + " [" + unit_shown + "]" : std::string(f.title());
  const float label_end = ImGui::GetCursorPosX() + ImGui::CalcTextSize(text.c_str()).x + ImGui::GetStyle().ItemSpacing.x;
  ImGui::TextUnformatted(text.c_str());
  field_tip(f);
  // the widgets line up at half the width; a longer label pushes its widget to the right
  ImGui::SameLine(std::max(ImGui::GetWindowContentRegionMax().x * 0.5f, label_end));
  ImGui::SetNextItemWidth(-FLT_MIN);
}

bool draw_field(const char* id, const Field& f, double& v) {
  const ShownUnit u = shown_unit(f.unit);
  double shown = v * u.scale;
  field_label(id, f, u.label);
  // keep it in its range (in the unit shown): a closed bound is reached, saying so; an open
  // one is not (the edit is refused, saying why)
  const bool edited = input_number(id, shown, field_range(f, u.scale), "%.6g", u.label);
  field_tip(f);
  show_number_note(id);
  if (!edited || !std::isfinite(shown)) return false;
  double si = shown / u.scale;
  if (f.has_low()) si = std::max(si, f.lo);  // round-off of the unit's scale
  if (f.has_high()) si = std::min(si, f.hi);
  if (!f.in_range(si) || si == v) return false;
  v = si;
  return true;
}

bool draw_field(const char* id, const Field& f, int& v) {
  double shown = v;
  field_label(id, f, f.unit);
  NumberRange range = field_range(f, 1.0);
  range.integer = true;
  if (f.has_none) range.lo = std::min(range.lo, static_cast<double>(f.none_value)), range.lo_open = false;
  const bool edited = input_number(id, shown, range, "%.0f", f.unit);
  field_tip(f);
  show_number_note(id);
  if (!edited) return false;
  double d = shown;
  if (f.has_low()) d = std::max(d, f.lo);
  if (f.has_high()) d = std::min(d, f.hi);
  const int next = static_cast<int>(d);
  if (!(f.has_none && next == f.none_value) && !f.in_range(next)) return false;
  if (next == v) return false;
  v = next;
  return true;
}

bool draw_words(const char* id, const Field& f, int& index, const char* const* words, int count) {
  field_label(id, f, "");
  const bool changed = ImGui::Combo(id, &index, words, count);
  field_tip(f);
  return changed;
}

bool draw_field(const char* id, const Field& f, bool& v) {
  if (f.true_word) {
    const char* words[] = {f.true_word, f.false_word};
    int index = v ? 0 : 1;
    if (!draw_words(id, f, index, words, 2)) return false;
    v = index == 0;
    return true;
  }
  const bool changed = ImGui::Checkbox((std::string(f.title()) + id).c_str(), &v);
  field_tip(f);
  return changed;
}

bool draw_field(const char* id, const Field& f, std::string& v) {
  std::string text = v;
  field_label(id, f, "");
  const bool edited = ImGui::InputText(id, &text);
  field_tip(f);
  if (!edited || text == v) return false;
  if (f.not_empty && text.empty() && !f.omit_if_default) return false;
  v = text;
  return true;
}

template <class T>
bool draw_optional(const char* id, const Field& f, std::optional<T>& v) {
  bool set = v.has_value();
  if (ImGui::Checkbox((std::string("##set") + id).c_str(), &set)) {
    if (set) {
      T x{};
      if (f.has_low()) x = static_cast<T>(f.lo_open ? (f.has_high() ? 0.5 * (f.lo + f.hi) : f.lo + 1) : f.lo);
      v = x;
    } else {
      v.reset();
    }
    return true;
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("set: %s; unset: the default", f.title());
  ImGui::SameLine();
  if (!v) {
    ImGui::TextDisabled("%s: default", f.title());
    field_tip(f);
    return false;
  }
  T x = *v;
  if (!draw_field(id, f, x)) return false;
  v = x;
  return true;
}
bool draw_field(const char* id, const Field& f, std::optional<double>& v) { return draw_optional(id, f, v); }
bool draw_field(const char* id, const Field& f, std::optional<int>& v) { return draw_optional(id, f, v); }

bool draw_field(const char* id, const Field& f, std::array<double, 3>& v) {
  const ShownUnit u = shown_unit(f.unit);
  double shown[3] = {v[0] * u.scale, v[1] * u.scale, v[2] * u.scale};
  field_label(id, f, u.label);
  const bool edited = ImGui::InputScalarN(id, ImGuiDataType_Double, shown, 3, nullptr, nullptr, "%.4g", ImGuiInputTextFlags_CharsScientific);
  field_tip(f);
  if (!edited) return false;
  std::array<double, 3> next;
  for (int a = 0; a < 3; ++a) {
    next[a] = shown[a] / u.scale;
    if (!std::isfinite(next[a]) || (f.has_range() && !f.in_range(next[a]))) return false;
  }
  if (next == v) return false;
  v = next;
  return true;
}

void draw_summary(const char* id, const Field& f, size_t items, const char* what) {
  (void)id;
  ImGui::TextDisabled("%s: %zu %s", f.title(), items, what);
  field_tip(f);
}

namespace {

// sets the leaf at `path` of a spec to `value`: an edit copies only the one field drawn, not
// the whole design, every frame
template <class T>
std::function<void(RobotSpec&)> leaf_setter(std::string path, T value) {
  return [path = std::move(path), value = std::move(value)](RobotSpec& d) {
    for_each_leaf(d, "", [&](const std::string& p, const Field&, auto& member) {
      if constexpr (std::is_same_v<std::remove_cvref_t<decltype(member)>, T>)
        if (p == path) member = value;
    });
  };
}

// draws one leaf of the (unchanging) spec on a copy of its value; on an edit, its setter
template <class T>
bool draw_leaf(const std::string& p, const Field& f, const T& member, std::function<void(RobotSpec&)>& setter) {
  T value = member;
  if (!draw_field(("##" + p).c_str(), f, value)) return false;
  setter = leaf_setter(p, std::move(value));
  return true;
}

}  // namespace

bool edit_spec_field(Document& doc, const std::string& path) {
  const RobotSpec& s = doc.spec();
  std::string label;
  std::function<void(RobotSpec&)> setter;
  for_each_leaf(s, "", [&](const std::string& p, const Field& f, const auto& member) {
    if (p != path) return;
    if (draw_leaf(p, f, member, setter)) label = f.title();
  });
  if (setter) doc.edit(label, setter);
  return static_cast<bool>(setter);
}

namespace {
bool contains_folded(const std::string& text, const std::string& part) {
  auto lower = [](std::string x) {
    std::transform(x.begin(), x.end(), x.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return x;
  };
  return lower(text).find(lower(part)) != std::string::npos;
}
}  // namespace

void edit_all_fields(Document& doc, const std::string& filter) {
  const RobotSpec& s = doc.spec();
  std::string section, group, label;
  bool open = false;
  std::function<void(RobotSpec&)> setter;
  for_each_leaf(s, "", [&](const std::string& p, const Field& f, const auto& member) {
    // a section per top-level key; the file's own top-level fields (name, description) under "robot"
    const size_t cut = p.find_first_of(".[");
    const std::string top = cut == std::string::npos ? "robot" : p.substr(0, cut);
    if (!filter.empty()) {
      // filtered: every match shown, under its section's name, without folding
      if (!contains_folded(p, filter) && !contains_folded(f.title(), filter)) return;
      open = true;
    } else if (top != section) {
      section = top;
      group.clear();
      open = ImGui::CollapsingHeader(top.c_str());
    }
    if (!open) return;
    // the object the field belongs to ("cables[0]", "gaits.walk.target"), once above its fields
    const size_t dot = p.rfind('.');
    const std::string owner = dot == std::string::npos ? "" : p.substr(0, dot);
    if (owner != group && (owner != top || !filter.empty())) ImGui::TextDisabled("%s", owner.empty() ? "robot" : owner.c_str());
    group = owner;
    std::function<void(RobotSpec&)> edited;
    if (draw_leaf(p, f, member, edited) && !setter) {
      setter = std::move(edited);
      label = f.title();
    }
  });
  if (setter) doc.edit(label, setter);
}

}  // namespace sinew::ui
