#pragma once
// Field: what a stored member of a struct is, declared once beside the struct. Each
// stored struct S has a function
//   template <class V, FieldsOf<S> T> void visit_fields(V& v, T& s) { v(Field("key")..., s.member); ... }
// that lists its members in file order, and everything that touches the data walks that
// list: the JSON archive reads, writes and range-checks it (common/json_archive.hpp), the
// editor draws a widget per field (ui/field_widgets.hpp), the robot-file reference is
// generated from it and the tests set and round-trip every field. A new stored field is
// then its member and one line in its list (Drake's Serialize(Archive*) pattern).
// Enums stored as words declare their words once: `std::span<const EnumWord<E>> enum_words(E)`.
#include <cmath>
#include <concepts>
#include <cstdio>
#include <limits>
#include <span>
#include <string>
#include <type_traits>

namespace sinew {

// the one number format of messages and generated text: round-trips what people type
inline std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// the visited struct, const or not
template <class T, class S>
concept FieldsOf = std::same_as<std::remove_const_t<T>, S>;

template <class E>
struct EnumWord {
  E value;
  const char* word;
};

template <class E>
concept WordEnum = std::is_enum_v<E> && requires(E e) {
  { enum_words(e) } -> std::convertible_to<std::span<const EnumWord<E>>>;
};

template <WordEnum E>
const char* enum_word(E e) {
  for (const EnumWord<E>& w : enum_words(E{}))
    if (w.value == e) return w.word;
  return nullptr;
}

// "\"a\", \"b\" or \"c\""
template <WordEnum E>
std::string enum_word_list() {
  const auto words = enum_words(E{});
  std::string s;
  for (size_t i = 0; i < words.size(); ++i)
    s += std::string(i == 0 ? "" : (i + 1 == words.size() ? " or " : ", ")) + "\"" + words[i].word + "\"";
  return s;
}

struct Field {
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  const char* key = "";
  const char* label = nullptr;  // for people (the editor, the reference); nullptr: the key
  const char* unit = "";        // SI unit of the stored value; "" when dimensionless
  const char* help = nullptr;   // one sentence for the reference and the editor's tooltip
  // the range a number (or each number of an array) must lie in
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  const char* why_low = nullptr;   // said when the lower bound fails (a one-sided message)
  const char* why_high = nullptr;  // said when the upper bound fails
  const char* shape = nullptr;     // what an array looks like, for its messages ("[x, y, z] in metres")
  const char* true_word = nullptr;  // a flag stored as one of two words
  const char* false_word = nullptr;
  bool is_required = false;    // the reader refuses an object without it
  bool omit_if_default = false;  // the writer leaves it out when it equals its type's default
  bool not_empty = false;      // a string that must not be empty
  bool hex_ok = false;         // an integer that may also be written as a string ("0x80")
  bool has_none = false;       // an integer stored as null when it equals none_value
  long long none_value = 0;
  // a number (or each number of an array) JSON cannot always hold: a diverged state or a
  // failed step's residual is NaN or infinite, and JSON has neither, so it is stored as null
  // and null reads back as NaN (the range applies to the finite values)
  bool null_nonfinite = false;
  bool applies = true;         // false: this field does not apply to this object (see only_if)
  const char* not_applicable = nullptr;

  constexpr Field(const char* k) : key(k) {}

  constexpr Field rekey(const char* k) const { Field f = *this; f.key = k; return f; }  // a shared field's key
  constexpr Field named(const char* l) const { Field f = *this; f.label = l; return f; }
  constexpr Field in(const char* u) const { Field f = *this; f.unit = u; return f; }
  constexpr Field about(const char* h) const { Field f = *this; f.help = h; return f; }
  constexpr Field gt(double v, const char* why = nullptr) const { Field f = *this; f.lo = v; f.lo_open = true; f.why_low = why; return f; }
  constexpr Field ge(double v, const char* why = nullptr) const { Field f = *this; f.lo = v; f.lo_open = false; f.why_low = why; return f; }
  constexpr Field lt(double v, const char* why = nullptr) const { Field f = *this; f.hi = v; f.hi_open = true; f.why_high = why; return f; }
  constexpr Field le(double v, const char* why = nullptr) const { Field f = *this; f.hi = v; f.hi_open = false; f.why_high = why; return f; }
  constexpr Field within(double l, double h) const { return ge(l).le(h); }  // [l, h]
  constexpr Field shaped(const char* s) const { Field f = *this; f.shape = s; return f; }
  constexpr Field words(const char* t, const char* fl) const { Field f = *this; f.true_word = t; f.false_word = fl; return f; }
  constexpr Field required() const { Field f = *this; f.is_required = true; return f; }
  constexpr Field omit_default() const { Field f = *this; f.omit_if_default = true; return f; }
  constexpr Field nonempty() const { Field f = *this; f.not_empty = true; return f; }
  constexpr Field hex() const { Field f = *this; f.hex_ok = true; return f; }
  constexpr Field none(long long v) const { Field f = *this; f.has_none = true; f.none_value = v; return f; }
  constexpr Field nonfinite_as_null() const { Field f = *this; f.null_nonfinite = true; return f; }
  // the field is stored only when `condition` holds; otherwise the reader refuses it with `why`
  constexpr Field only_if(bool condition, const char* why) const {
    Field f = *this;
    f.applies = condition;
    f.not_applicable = why;
    return f;
  }

  const char* title() const { return label ? label : key; }
  bool has_low() const { return lo > -kInf; }
  bool has_high() const { return hi < kInf; }
  bool has_range() const { return has_low() || has_high(); }

  // "(0, 1]", ">= 0", "<= 1e+12": the range as the reference writes it ("" when unbounded)
  std::string range_text() const {
    if (has_low() && has_high())
      return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + (hi_open ? ")" : "]");
    if (has_low()) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
    if (has_high()) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
    return "";
  }
  bool in_range(double v) const {
    return std::isfinite(v) && !(has_low() && (lo_open ? !(v > lo) : !(v >= lo))) &&
           !(has_high() && (hi_open ? !(v < hi) : !(v <= hi)));
  }
  // what is wrong with `v`, or "" when it lies in the range
  std::string range_error(double v) const {
    if (!std::isfinite(v)) return "must be a finite number, got " + format_number(v);
    if (in_range(v)) return "";
    const bool low_fails = has_low() && (lo_open ? !(v > lo) : !(v >= lo));
    if (has_low() && has_high() && !why_low && !why_high) return "must be in " + range_text() + ", got " + format_number(v);
    const char* why = low_fails ? why_low : why_high;
    const std::string bound = low_fails ? std::string(lo_open ? "> " : ">= ") + format_number(lo)
                                        : std::string(hi_open ? "< " : "<= ") + format_number(hi);
    return "must be " + bound + ", got " + format_number(v) + (why ? std::string(" (") + why + ")" : "");
  }
};

// Fields of one struct that the file keeps together in an object of their own (a result's
// "robot": {"path", "name", ...}): `fn(g)` lists them with the group's visitor `g`. The
// archive's visitors and the leaf walk nest them under `f.key`; a visitor without a
// group() (a counter) sees them as fields of the struct itself.
template <class V, class Fn>
void field_group(V& v, const Field& f, Fn&& fn) {
  if constexpr (requires { v.group(f, fn); }) v.group(f, fn);
  else fn(v);
}

// the number of members of an aggregate (brace-initialization probing): a test compares it
// with the number of fields a struct lists, so a member without a line fails a test
namespace detail {
// converts to a reference of any member type, and only from a prvalue, so that class
// templates with converting constructors (std::string from string_view-likes) stay unambiguous
struct AnyMember {
  template <class T>
  operator T&() const&& noexcept;
};
template <class T, class... A>
constexpr int aggregate_arity() {
  if constexpr (sizeof...(A) > 48) {
    return -1;
  } else if constexpr (requires { T{A{}..., AnyMember{}}; }) {
    return aggregate_arity<T, A..., AnyMember>();
  } else {
    return static_cast<int>(sizeof...(A));
  }
}
}  // namespace detail
template <class T>
constexpr int member_count() {
  return detail::aggregate_arity<T>();
}

// counts the fields a struct lists
struct FieldCounter {
  int n = 0;
  template <class T>
  void operator()(const Field&, const T&) {
    ++n;
  }
};
template <class S>
int field_count() {
  FieldCounter c;
  const S s{};
  visit_fields(c, s);
  return c.n;
}

}  // namespace sinew
