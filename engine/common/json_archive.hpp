#pragma once
// The JSON archive: reads, writes and range-checks any struct that lists its fields
// (common/field.hpp), nested structs, arrays and maps of them included. Reading is
// strict: unknown keys, wrong types, non-finite numbers, out-of-range values and (in
// parse_json_text) duplicate keys are errors that name the field by its JSON path and,
// where the parser knows it, the line. There is no other JSON reader for stored structs.
// One file, read whole: the reader, the writer and the checker are the same switch over the
// stored types three times, and they stay in step because they are read side by side.
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "common/field.hpp"
#include "common/field_leaves.hpp"
#include "common/result.hpp"

namespace sinew {

// the one JSON type: keeps key order, so files read the way they were written
using Json = nlohmann::ordered_json;

// thrown by the readers below and caught at the boundary (read_fields, the file readers)
struct ArchiveFailure {
  std::string message;
};
[[noreturn]] void archive_fail(const std::string& path, const std::string& reason);

// parses `text` as JSON and finds what the DOM parser cannot report by field: duplicate
// keys (nlohmann silently keeps the last) and numbers too large for a double (1e999);
// syntax errors carry nlohmann's line and column. `what` names the file in the empty
// case ("the robot file").
Result<Json> parse_json_text(const std::string& text, const std::string& what);

// "string \"x\"", "number 1.5", "true": a value for "got ..." in messages
std::string describe_json(const Json& v);

// scalar readers: each names `path` on failure
const Json& json_object(const Json& v, const std::string& path);
const Json& json_array(const Json& v, const std::string& path);
double json_double(const Json& v, const std::string& path);
int json_int(const Json& v, const std::string& path);
bool json_bool(const Json& v, const std::string& path);
std::string json_string(const Json& v, const std::string& path);

// A stored type whose JSON shape the field list cannot say (a matrix stored by columns, a
// value that is a word or an object) archives itself: it provides, found by ADL,
//   void archive_read(const Json& j, const std::string& path, T& out);  // archive_fail on error
//   Json archive_write(const T& v);
// and is then a member type like any other. (A view of const members, written only,
// needs only archive_write.)
template <class T>
concept SelfReadable = requires(const Json& j, const std::string& path, T& out) { archive_read(j, path, out); };
template <class T>
concept SelfWritable = requires(const T& v) {
  { archive_write(v) } -> std::convertible_to<Json>;
};
template <class T>
concept SelfArchived = SelfReadable<T> || SelfWritable<T>;

// checks a file's "format" and "version" keys: `format` must match, and a version above
// `max_version` was written by a newer Sinew (then the message says so)
void check_file_format(const Json& j, const char* format, int max_version, const char* what);

namespace archive_detail {

// a fixed-size Eigen column vector of doubles (Vector2d, Vector3d): stored as [x, y(, z)]
template <class T>
struct is_fixed_vector : std::false_type {};
template <int N>
struct is_fixed_vector<Eigen::Matrix<double, N, 1>> : std::bool_constant<(N > 0)> {};

template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};
template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {};
template <class T>
struct is_std_array : std::false_type {};
template <class T, size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};
template <class T>
struct is_string_map : std::false_type {};
template <class T>
struct is_string_map<std::map<std::string, T>> : std::true_type {};

// a field's settings for the elements of an array it holds: the range and shape carry over
inline Field element_of(const Field& f) {
  Field e = f;
  e.is_required = false;
  e.omit_if_default = false;
  return e;
}

inline void check_range(const Field& f, double v, const std::string& path) {
  if (f.null_nonfinite && !std::isfinite(v)) return;  // stored as null
  if (f.has_range() || !std::isfinite(v))
    if (std::string e = f.range_error(v); !e.empty()) archive_fail(path, e);
}

template <class T>
void read_value(const Json& j, const std::string& path, const Field& f, T& out);

// one number of a field (or of its array), range-checked; null is NaN where the field says so
inline double read_number(const Json& j, const std::string& path, const Field& f) {
  if (f.null_nonfinite && j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  const double d = json_double(j, path);
  check_range(f, d, path);
  return d;
}
inline Json write_number(const Field& f, double v) {
  // null in the DOM itself, not only in dumped text, so that what write_fields gives reads back
  return f.null_nonfinite && !std::isfinite(v) ? Json(nullptr) : Json(v);
}

// strict: every problem is an error; lenient (settings, what a damaged file still holds):
// unknown keys are skipped and a field that cannot be read keeps its default
enum class ReadMode { kStrict, kLenient };

// reads the fields of one object; unknown keys are refused when it finishes
class JsonReader {
 public:
  JsonReader(const Json& j, std::string path, std::vector<std::string> extra_keys = {},
             ReadMode mode = ReadMode::kStrict)
      : j_(json_object(j, path)), path_(std::move(path)), keys_(std::move(extra_keys)), mode_(mode) {}

  template <class T>
  void operator()(const Field& f, T& member) {
    keys_.emplace_back(f.key);
    const bool present = j_.contains(f.key);
    const std::string p = json_key_path(path_, f.key);
    if (!f.applies) {
      if (present) archive_fail(p, f.not_applicable ? f.not_applicable : "does not apply here");
      return;
    }
    if (!present) {
      if (f.is_required) archive_fail(p, "missing");
      return;
    }
    if (mode_ == ReadMode::kStrict) return read_value(j_.at(f.key), p, f, member);
    if constexpr (!std::is_copy_assignable_v<T>) {  // a view of other members: read in place
      try {
        read_value(j_.at(f.key), p, f, member);
      } catch (const ArchiveFailure&) {
      }
    } else {
      T value = member;
      try {
        read_value(j_.at(f.key), p, f, value);
        member = std::move(value);
      } catch (const ArchiveFailure&) {  // lenient: the field keeps its default
      }
    }
  }

  template <class Fn>
  void group(const Field& f, Fn&& fn) {
    keys_.emplace_back(f.key);
    if (!f.applies || !j_.contains(f.key)) {
      if (f.applies && f.is_required) archive_fail(json_key_path(path_, f.key), "missing");
      return;
    }
    if (mode_ == ReadMode::kLenient && !j_.at(f.key).is_object()) return;
    JsonReader sub(j_.at(f.key), json_key_path(path_, f.key), {}, mode_);
    fn(sub);
    sub.finish();
  }

  void finish() const {
    if (mode_ == ReadMode::kLenient) return;
    for (const auto& item : j_.items()) {
      bool known = false;
      for (const std::string& k : keys_) known = known || item.key() == k;
      if (known) continue;
      std::string list;
      for (const std::string& k : keys_) list += (list.empty() ? "" : ", ") + k;
      archive_fail(json_key_path(path_, item.key()), "unknown key (expected one of: " + list + ")");
    }
  }

 private:
  const Json& j_;
  std::string path_;
  std::vector<std::string> keys_;
  ReadMode mode_;
};

template <class T>
void read_value(const Json& j, const std::string& path, const Field& f, T& out) {
  if constexpr (std::is_same_v<T, double>) {
    out = read_number(j, path, f);
  } else if constexpr (std::is_same_v<T, int>) {
    if (f.has_none && j.is_null()) {
      out = static_cast<int>(f.none_value);
      return;
    }
    if (f.hex_ok && j.is_string()) {
      const std::string t = j.get<std::string>();
      char* end = nullptr;
      const long a = std::strtol(t.c_str(), &end, 0);
      if (t.empty() || *end != '\0' || a < INT_MIN || a > INT_MAX)
        archive_fail(path, "expected an integer like 128 or \"0x80\", got " + describe_json(j));
      out = static_cast<int>(a);
    } else {
      out = json_int(j, path);
    }
    check_range(f, out, path);
  } else if constexpr (std::is_same_v<T, bool>) {
    if (f.true_word) {
      if (j == f.true_word) out = true;
      else if (j == f.false_word) out = false;
      else
        archive_fail(path, std::string("expected \"") + f.true_word + "\" or \"" + f.false_word + "\", got " +
                               describe_json(j));
    } else {
      out = json_bool(j, path);
    }
  } else if constexpr (std::is_same_v<T, std::string>) {
    out = json_string(j, path);
    if (f.not_empty && out.empty()) archive_fail(path, "must not be empty");
  } else if constexpr (WordEnum<T>) {
    if (j.is_string())
      for (const EnumWord<T>& w : enum_words(T{}))
        if (j == w.word) {
          out = w.value;
          return;
        }
    archive_fail(path, "expected " + enum_word_list<T>() + ", got " + describe_json(j));
  } else if constexpr (SelfReadable<T>) {
    archive_read(j, path, out);
  } else if constexpr (std::is_same_v<T, Json>) {
    out = j;
  } else if constexpr (is_fixed_vector<T>::value) {
    if (!j.is_array() || j.size() != static_cast<size_t>(T::RowsAtCompileTime))
      archive_fail(path, std::string("expected ") +
                             (f.shape ? f.shape : std::to_string(T::RowsAtCompileTime) + " numbers in an array"));
    for (int i = 0; i < T::RowsAtCompileTime; ++i)
      out[i] = read_number(j[static_cast<size_t>(i)], json_index_path(path, static_cast<size_t>(i)), f);
  } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
    const Json& a = json_array(j, path);
    out.resize(static_cast<Eigen::Index>(a.size()));
    for (size_t i = 0; i < a.size(); ++i) out[static_cast<Eigen::Index>(i)] = read_number(a[i], json_index_path(path, i), f);
  } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {  // an array of rows
    const Json& a = json_array(j, path);
    const size_t cols = a.empty() ? 0 : json_array(a[0], json_index_path(path, 0)).size();
    out.resize(static_cast<Eigen::Index>(a.size()), static_cast<Eigen::Index>(cols));
    for (size_t r = 0; r < a.size(); ++r) {
      const std::string row = json_index_path(path, r);
      if (json_array(a[r], row).size() != cols)
        archive_fail(row, "every row needs the same number of values (" + std::to_string(cols) + ")" +
                              (f.shape ? std::string("; expected ") + f.shape : std::string()));
      for (size_t c = 0; c < cols; ++c)
        out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = read_number(a[r][c], json_index_path(row, c), f);
    }
  } else if constexpr (is_optional<T>::value) {
    if (j.is_null()) {
      out.reset();
      return;
    }
    typename T::value_type v{};
    read_value(j, path, f, v);
    out = std::move(v);
  } else if constexpr (is_std_array<T>::value) {
    const Json& a = json_array(j, path);
    if (a.size() != out.size())
      archive_fail(path, "expected " + (f.shape ? std::string(f.shape) : std::to_string(out.size()) + " numbers") +
                             ", got " + std::to_string(a.size()) + " numbers");
    const Field e = element_of(f);
    for (size_t i = 0; i < out.size(); ++i) read_value(a[i], json_index_path(path, i), e, out[i]);
  } else if constexpr (is_vector<T>::value) {
    const Json& a = json_array(j, path);
    T v;
    v.reserve(a.size());
    const Field e = element_of(f);
    for (size_t i = 0; i < a.size(); ++i) {
      typename T::value_type x{};
      read_value(a[i], json_index_path(path, i), e, x);
      v.push_back(std::move(x));
    }
    out = std::move(v);
  } else if constexpr (is_string_map<T>::value) {
    const Json& o = json_object(j, path);
    T m;
    const Field e = element_of(f);
    for (const auto& item : o.items()) {
      typename T::mapped_type x{};
      // a keyed struct knows its key (a gait's name is its key in "gaits")
      if constexpr (requires { x.name = item.key(); }) x.name = item.key();
      read_value(item.value(), json_key_path(path, item.key()), e, x);
      m[item.key()] = std::move(x);
    }
    out = std::move(m);
  } else {
    static_assert(Archived<T>, "a stored member's type must be a number, flag, string, word enum, array, map or a struct with visit_fields");
    JsonReader r(j, path);
    visit_fields(r, out);
    r.finish();
  }
}

template <class T>
Json write_value(const Field& f, const T& v);

class JsonWriter {
 public:
  explicit JsonWriter(Json& j) : j_(j) {}
  template <class T>
  void operator()(const Field& f, const T& member) {
    if (!f.applies) return;
    if constexpr (is_optional<T>::value) {
      if (!member) return;  // an absent optional stays absent
    }
    if constexpr (std::default_initializable<T> && std::equality_comparable<T>) {
      if (f.omit_if_default && member == T{}) return;
    }
    j_[f.key] = write_value(f, member);
  }
  template <class Fn>
  void group(const Field& f, Fn&& fn) {
    if (!f.applies) return;
    Json o = Json::object();
    JsonWriter w(o);
    fn(w);
    j_[f.key] = std::move(o);
  }

 private:
  Json& j_;
};

template <class T>
Json write_value(const Field& f, const T& v) {
  if constexpr (std::is_same_v<T, int>) {
    if (f.has_none && v == f.none_value) return Json(nullptr);
    return Json(v);
  } else if constexpr (std::is_same_v<T, bool>) {
    if (f.true_word) return Json(v ? f.true_word : f.false_word);
    return Json(v);
  } else if constexpr (std::is_same_v<T, double>) {
    return write_number(f, v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return Json(v);
  } else if constexpr (WordEnum<T>) {
    const char* w = enum_word(v);
    return w ? Json(w) : Json(nullptr);
  } else if constexpr (SelfWritable<T>) {
    return archive_write(v);
  } else if constexpr (std::is_same_v<T, Json>) {
    return v;
  } else if constexpr (is_fixed_vector<T>::value || std::is_same_v<T, Eigen::VectorXd>) {
    Json a = Json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(write_number(f, v[i]));
    return a;
  } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
    Json a = Json::array();
    for (Eigen::Index r = 0; r < v.rows(); ++r) {
      Json row = Json::array();
      for (Eigen::Index c = 0; c < v.cols(); ++c) row.push_back(write_number(f, v(r, c)));
      a.push_back(std::move(row));
    }
    return a;
  } else if constexpr (is_optional<T>::value) {
    return v ? write_value(f, *v) : Json(nullptr);
  } else if constexpr (is_std_array<T>::value || is_vector<T>::value) {
    Json a = Json::array();
    const Field e = element_of(f);
    for (const auto& x : v) a.push_back(write_value(e, x));
    return a;
  } else if constexpr (is_string_map<T>::value) {
    Json o = Json::object();
    const Field e = element_of(f);
    for (const auto& [k, x] : v) o[k] = write_value(e, x);
    return o;
  } else {
    static_assert(Archived<T>);
    Json o = Json::object();
    JsonWriter w(o);
    visit_fields(w, v);
    return o;
  }
}

template <class T>
void check_value(const std::string& path, const Field& f, const T& v);

// range-checks the fields of an object in memory (an edited spec)
class FieldChecker {
 public:
  explicit FieldChecker(std::string path) : path_(std::move(path)) {}
  template <class T>
  void operator()(const Field& f, const T& member) {
    if (f.applies) check_value(json_key_path(path_, f.key), f, member);
  }
  template <class Fn>
  void group(const Field& f, Fn&& fn) {
    if (!f.applies) return;
    FieldChecker c(json_key_path(path_, f.key));
    fn(c);
  }

 private:
  std::string path_;
};

template <class T>
void check_value(const std::string& path, const Field& f, const T& v) {
  if constexpr (std::is_same_v<T, double>) {
    check_range(f, v, path);
  } else if constexpr (std::is_same_v<T, int>) {
    if (!(f.has_none && v == f.none_value)) check_range(f, v, path);
  } else if constexpr (std::is_same_v<T, std::string>) {
    // an omitted-when-empty string is absent when empty: only a file can give it empty
    if (f.not_empty && !f.omit_if_default && v.empty()) archive_fail(path, "must not be empty");
  } else if constexpr (WordEnum<T>) {
    if (!enum_word(v)) archive_fail(path, "expected " + enum_word_list<T>());
  } else if constexpr (is_fixed_vector<T>::value || std::is_same_v<T, Eigen::VectorXd>) {
    for (Eigen::Index i = 0; i < v.size(); ++i) check_range(f, v[i], json_index_path(path, static_cast<size_t>(i)));
  } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
    for (Eigen::Index r = 0; r < v.rows(); ++r)
      for (Eigen::Index c = 0; c < v.cols(); ++c)
        check_range(f, v(r, c), json_index_path(json_index_path(path, static_cast<size_t>(r)), static_cast<size_t>(c)));
  } else if constexpr (SelfArchived<T> || std::is_same_v<T, Json>) {
    // a self-archived value is checked by its reader
  } else if constexpr (is_optional<T>::value) {
    if (v) check_value(path, f, *v);
  } else if constexpr (is_std_array<T>::value || is_vector<T>::value) {
    const Field e = element_of(f);
    for (size_t i = 0; i < v.size(); ++i) check_value(json_index_path(path, i), e, v[i]);
  } else if constexpr (is_string_map<T>::value) {
    const Field e = element_of(f);
    for (const auto& [k, x] : v) check_value(json_key_path(path, k), e, x);
  } else if constexpr (std::is_same_v<T, bool>) {
  } else {
    static_assert(Archived<T>);
    FieldChecker c(path);
    visit_fields(c, v);
  }
}

}  // namespace archive_detail

// the fields of `s` from the object `j` (at `path`); `extra_keys` are keys the caller
// reads itself ("format", "version"). Throws ArchiveFailure; see read_fields for a Result.
template <Archived S>
void read_fields_or_throw(const Json& j, const std::string& path, S& s, std::vector<std::string> extra_keys = {}) {
  archive_detail::JsonReader r(j, path, std::move(extra_keys));
  visit_fields(r, s);
  r.finish();
}

// a whole file: its "format" and "version" checked (check_file_format), then the fields of
// `s`; an error starts with `source` (the file's path)
template <Archived S>
Result<S> read_document(const Json& j, const char* format, int max_version, const char* what,
                        const std::string& source, S s = S{}) {
  try {
    check_file_format(j, format, max_version, what);
    read_fields_or_throw(j, "", s, {"format", "version"});
  } catch (const ArchiveFailure& f) {
    return Error::invalid(source + ": " + f.message);
  }
  return s;
}

template <Archived S>
Result<S> read_fields(const Json& j, const std::string& path, S s = S{}) {
  try {
    read_fields_or_throw(j, path, s);
  } catch (const ArchiveFailure& f) {
    return Error::invalid(f.message);
  }
  return s;
}

// what `j` holds of the fields of `s`, skipping what it cannot read (settings: a damaged
// file loses only what is damaged); a `j` that is not an object gives `s` unchanged
template <Archived S>
S read_fields_lenient(const Json& j, S s = S{}) {
  if (!j.is_object()) return s;
  archive_detail::JsonReader r(j, "", {}, archive_detail::ReadMode::kLenient);
  visit_fields(r, s);
  return s;
}

// the fields of `s` as a JSON object, in list order (defaults and absent optionals as each field says)
template <Archived S>
Json write_fields(const S& s) {
  Json o = Json::object();
  archive_detail::JsonWriter w(o);
  visit_fields(w, s);
  return o;
}

// every field's range, non-empty strings and enum words; the first problem names its path
template <Archived S>
Status check_fields(const S& s, const std::string& path = "") {
  try {
    archive_detail::FieldChecker c(path);
    visit_fields(c, s);
  } catch (const ArchiveFailure& f) {
    return Error::invalid(f.message);
  }
  return ok_status();
}

}  // namespace sinew
