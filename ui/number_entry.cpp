#include "ui/number_entry.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace sinew::ui {
namespace {

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// what is being typed and cannot be read yet: a sign, a point, an exponent without its digits
bool incomplete(const std::string& t) {
  if (t.empty() || t == "-" || t == "+" || t == "." || t == "-." || t == "+.") return true;
  const char last = t.back();
  if (last == 'e' || last == 'E') return true;
  if ((last == '-' || last == '+') && t.size() >= 2 && (t[t.size() - 2] == 'e' || t[t.size() - 2] == 'E')) return true;
  return false;
}

}  // namespace

std::string NumberRange::text(const std::string& unit) const {
  const bool low = std::isfinite(lo), high = std::isfinite(hi);
  const std::string u = unit.empty() ? "" : " " + unit;
  if (low && high) return std::string(lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + (hi_open ? ")" : "]") + u;
  if (low) return std::string(lo_open ? "> " : ">= ") + number_text(lo) + u;
  if (high) return std::string(hi_open ? "< " : "<= ") + number_text(hi) + u;
  return "any number";
}

NumberEntry parse_number(const std::string& raw, const NumberRange& range, const std::string& unit) {
  NumberEntry e;
  size_t a = 0, b = raw.size();
  while (a < b && std::isspace(static_cast<unsigned char>(raw[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(raw[b - 1]))) --b;
  const std::string t = raw.substr(a, b - a);
  if (incomplete(t)) return e;
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(t.c_str(), &end);
  const bool overflow = errno == ERANGE && std::isinf(v);
  if (end != t.c_str() + t.size() || (!std::isfinite(v) && !overflow) || t.find_first_of("xXnN") != std::string::npos) {
    e.kind = NumberEntry::Kind::kRefused;
    e.note = "'" + t + "' is not a number";
    return e;
  }
  const std::string range_text = "the range is " + range.text(unit);
  if (v < range.lo || (range.lo_open && v <= range.lo)) {
    if (range.lo_open) {
      e.kind = NumberEntry::Kind::kRefused;
      e.note = "not applied: " + t + " is not above " + number_text(range.lo) + " (" + range_text + ")";
      return e;
    }
    v = range.lo;
    e.clamped = true;
    e.note = "clamped to " + number_text(v) + " (" + range_text + ")";
  } else if (v > range.hi || (range.hi_open && v >= range.hi)) {
    if (range.hi_open) {
      e.kind = NumberEntry::Kind::kRefused;
      e.note = "not applied: " + t + " is not below " + number_text(range.hi) + " (" + range_text + ")";
      return e;
    }
    v = range.hi;
    e.clamped = true;
    e.note = "clamped to " + number_text(v) + " (" + range_text + ")";
  }
  if (range.integer && v != std::round(v)) {
    v = std::round(v);
    e.clamped = true;
    e.note = "rounded to " + number_text(v) + " (whole numbers only)";
  }
  if (!std::isfinite(v)) {
    e.kind = NumberEntry::Kind::kRefused;
    e.clamped = false;
    e.note = "not applied: " + t + " is too large a number";
    return e;
  }
  e.kind = NumberEntry::Kind::kValue;
  e.value = v;
  return e;
}

}  // namespace sinew::ui
