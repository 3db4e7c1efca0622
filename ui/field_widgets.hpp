#pragma once
// Widgets drawn from the field lists (common/field.hpp): any stored field, found by its
// path, with its label, unit, range and help as its declaration gives them. A number is
// shown in the unit people read (Pa as kPa, kg as g, m as mm) and kept in its range; an
// edit of the design is one undo step named after the field (a drag merges into one).
#include <string>

#include "common/json_archive.hpp"
#include "ui/document.hpp"
#include "ui/number_entry.hpp"

namespace sinew::ui {

// a stored SI unit as shown: "kPa" for "Pa" (x 1e-3), "g" for "kg" (x 1e3), ...
struct ShownUnit {
  const char* label;
  double scale;  // shown = stored * scale
};
ShownUnit shown_unit(const char* si_unit);
// a field's range in the unit shown (stored * scale)
NumberRange field_range(const Field& f, double scale);

// one widget per kind of member; `id` keeps ImGui's ids apart; true when the value changed
bool draw_field(const char* id, const Field& f, double& v);
bool draw_field(const char* id, const Field& f, int& v);
bool draw_field(const char* id, const Field& f, bool& v);
bool draw_field(const char* id, const Field& f, std::string& v);
bool draw_field(const char* id, const Field& f, std::optional<double>& v);
bool draw_field(const char* id, const Field& f, std::optional<int>& v);
bool draw_field(const char* id, const Field& f, std::array<double, 3>& v);
// word enums: a combo of their words
template <WordEnum E>
bool draw_field(const char* id, const Field& f, E& v);
// lists edited by the viewport's tools (nodes, path points, keyframes): shown, not edited here
template <class T>
bool draw_field(const char* id, const Field& f, T& v);

// the leaf at `path` of `s` ("target.speed" of a gait; "material.youngs_modulus" of a spec);
// false when it changed nothing (or `s` has no such field, as when it does not apply)
template <class S>
bool edit_field(S& s, const std::string& path) {
  bool changed = false;
  for_each_leaf(s, "", [&](const std::string& p, const Field& f, auto& member) {
    if (p == path) changed = draw_field(("##" + p).c_str(), f, member);
  });
  return changed;
}

// the design's field at `path`, edited as one undo step; true when it changed
bool edit_spec_field(Document& doc, const std::string& path);

// every field of the robot file, one collapsing section per top-level key; `filter` keeps
// the fields whose path or label contains it
void edit_all_fields(Document& doc, const std::string& filter);

// ---------------------------------------------------------------- templates

void field_label(const char* id, const Field& f, const char* unit_shown);
void field_tip(const Field& f);
bool draw_words(const char* id, const Field& f, int& index, const char* const* words, int count);

template <WordEnum E>
bool draw_field(const char* id, const Field& f, E& v) {
  const auto words = enum_words(E{});
  const char* names[16];
  int index = 0, n = 0;
  for (const auto& w : words) {
    if (w.value == v) index = n;
    if (n < 16) names[n++] = w.word;
  }
  if (!draw_words(id, f, index, names, n)) return false;
  v = words[static_cast<size_t>(index)].value;
  return true;
}

void draw_summary(const char* id, const Field& f, size_t items, const char* what);

template <class T>
bool draw_field(const char* id, const Field& f, T& v) {
  if constexpr (requires { v.size(); }) draw_summary(id, f, v.size(), "items");
  return false;
}

}  // namespace sinew::ui
