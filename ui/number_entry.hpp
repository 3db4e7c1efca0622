#pragma once
// A number typed into a field, without ImGui: the text is read as C reads it (strtod:
// "1e9", "-2.5e-3", "0.5"), and a number outside the field's range is clamped to the bound
// it crossed, saying so ("clamped to 1e+06 (the range is [0, 1e+06] kPa)"). An open bound
// cannot be reached: a number beyond it is refused. The widgets (ui/widgets.hpp) show it.
#include <limits>
#include <string>

namespace sinew::ui {

struct NumberRange {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool integer = false;  // whole numbers only (a fraction is rounded, saying so)
  std::string text(const std::string& unit = "") const;  // "[0, 100] mm", "> 0 kPa", "any number"
};

struct NumberEntry {
  enum class Kind {
    kIncomplete,  // nothing to apply yet: empty, "-", "1e", "2e-" (being typed)
    kValue,       // `value` is in the range
    kRefused,     // not a number, not finite, or beyond an open bound: `note` says why
  };
  Kind kind = Kind::kIncomplete;
  double value = 0;
  bool clamped = false;  // the number typed was outside the range: `value` is the bound (or rounded)
  std::string note;      // for the user, when clamped, rounded or refused
};
NumberEntry parse_number(const std::string& text, const NumberRange& range, const std::string& unit = "");

}  // namespace sinew::ui
