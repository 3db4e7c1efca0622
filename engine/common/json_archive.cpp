// The JSON archive's text layer: strict parsing (duplicate keys, overflowing numbers,
// syntax errors with their line) and the scalar readers every field reader uses.
#include "common/json_archive.hpp"

#include <algorithm>
#include <set>

namespace sinew {

void archive_fail(const std::string& path, const std::string& reason) {
  throw ArchiveFailure{(path.empty() ? std::string("(top level)") : path) + ": " + reason};
}

std::string json_key_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string json_index_path(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string describe_json(const Json& v) {
  if (v.is_string()) return "string \"" + v.get<std::string>() + "\"";
  if (v.is_number_float()) return "number " + format_number(v.get<double>());
  if (v.is_number()) return "number " + v.dump();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return v.type_name();
}

const Json& json_object(const Json& v, const std::string& path) {
  if (!v.is_object()) archive_fail(path, std::string("expected an object, got ") + v.type_name());
  return v;
}

const Json& json_array(const Json& v, const std::string& path) {
  if (!v.is_array()) archive_fail(path, std::string("expected an array, got ") + v.type_name());
  return v;
}

double json_double(const Json& v, const std::string& path) {
  if (!v.is_number()) archive_fail(path, std::string("expected a number, got ") + v.type_name());
  const double d = v.get<double>();
  if (!std::isfinite(d)) archive_fail(path, "must be a finite number, got " + format_number(d) + " (the number is too large)");
  return d;
}

int json_int(const Json& v, const std::string& path) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(INT_MAX)) archive_fail(path, "integer " + v.dump() + " is out of range");
    return static_cast<int>(u);
  }
  if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i > INT_MAX || i < INT_MIN) archive_fail(path, "integer " + v.dump() + " is out of range");
    return static_cast<int>(i);
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    // tolerate 3.0 from tools that write every number as a float
    if (!std::isfinite(d) || d != std::floor(d)) archive_fail(path, "expected an integer, got " + describe_json(v));
    if (d < INT_MIN || d > INT_MAX) archive_fail(path, "integer " + format_number(d) + " is out of range");
    return static_cast<int>(d);
  }
  archive_fail(path, std::string("expected an integer, got ") + v.type_name());
}

bool json_bool(const Json& v, const std::string& path) {
  if (!v.is_boolean()) archive_fail(path, std::string("expected true or false, got ") + v.type_name());
  return v.get<bool>();
}

std::string json_string(const Json& v, const std::string& path) {
  if (!v.is_string()) archive_fail(path, std::string("expected a string, got ") + v.type_name());
  return v.get<std::string>();
}

namespace {

// A first pass over the text with nlohmann's SAX interface, tracking the JSON path of
// every value, for what the DOM parser cannot report by field.
class Scanner {
 public:
  explicit Scanner(const std::string& text) : text_(text) {}

  bool null() { return element_done(); }
  bool boolean(bool) { return element_done(); }
  bool number_integer(Json::number_integer_t) { return element_done(); }
  bool number_unsigned(Json::number_unsigned_t) { return element_done(); }
  bool number_float(Json::number_float_t, const Json::string_t&) { return element_done(); }
  bool string(Json::string_t&) { return element_done(); }
  bool binary(Json::binary_t&) { return element_done(); }
  bool start_object(std::size_t) {
    frames_.push_back({false, 0, {}, {}});
    return true;
  }
  bool start_array(std::size_t) {
    frames_.push_back({true, 0, {}, {}});
    return true;
  }
  bool end_object() { return end_container(); }
  bool end_array() { return end_container(); }
  bool key(Json::string_t& k) {
    Frame& f = frames_.back();
    f.key = k;
    if (!f.keys.insert(k).second && duplicate_.empty())
      duplicate_ = current_path() + ": duplicate key (each key may appear only once; " +
                   line_column(key_position(keys_seen_) + 1) + ")";
    ++keys_seen_;
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception& ex) {
    if (ex.id == 406) {  // number overflow
      const std::string where = current_path().empty() ? "(top level)" : current_path();
      error_ = where + ": must be a finite number, got " + last_token + " (too large for a double; " +
               line_column(position) + ")";
    } else {
      // what() reads "[json.exception.parse_error.101] parse error at line L, column C: ..."
      std::string what = ex.what();
      if (const auto pos = what.find("] "); what.rfind("[json.exception", 0) == 0 && pos != std::string::npos)
        what = what.substr(pos + 2);
      error_ = "invalid JSON: " + what;
    }
    return false;
  }

  // the first problem found, or empty
  std::string problem() const { return error_.empty() ? duplicate_ : error_; }

 private:
  struct Frame {
    bool is_array;
    size_t index;
    std::string key;
    std::set<std::string> keys;
  };
  bool element_done() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
    return true;
  }
  bool end_container() {
    frames_.pop_back();
    return element_done();
  }
  std::string current_path() const {
    std::string p;
    for (const Frame& f : frames_) p = f.is_array ? json_index_path(p, f.index) : json_key_path(p, f.key);
    return p;
  }
  // where the n-th key (from 0) of the text starts: SAX events carry no position, so on a
  // duplicate this walks the text, which parsed this far, counting strings followed by ':'
  std::size_t key_position(std::size_t n) const {
    std::size_t count = 0;
    for (std::size_t i = 0; i < text_.size(); ++i) {
      if (text_[i] != '"') continue;
      const std::size_t start = i;
      for (++i; i < text_.size() && text_[i] != '"'; ++i)
        if (text_[i] == '\\') ++i;
      std::size_t next = i + 1;
      while (next < text_.size() && (text_[next] == ' ' || text_[next] == '\t' || text_[next] == '\r' || text_[next] == '\n'))
        ++next;
      if (next < text_.size() && text_[next] == ':' && count++ == n) return start;
    }
    return text_.size();
  }
  std::string line_column(std::size_t position) const {
    const std::size_t end = std::min(position, text_.size());
    std::size_t line = 1, column = 0;
    for (std::size_t i = 0; i < end; ++i) {
      if (text_[i] == '\n') {
        ++line;
        column = 0;
      } else {
        ++column;
      }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
  }

  const std::string& text_;
  std::vector<Frame> frames_;
  std::size_t keys_seen_ = 0;
  std::string duplicate_;
  std::string error_;
};

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r\n") == std::string::npos; }

}  // namespace

Result<Json> parse_json_text(const std::string& text, const std::string& what) {
  if (blank(text)) return Error::invalid(what + " is empty (expected a JSON object)");
  Scanner scanner(text);
  Json::sax_parse(text, &scanner);
  if (const std::string problem = scanner.problem(); !problem.empty()) return Error::invalid(problem);
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {  // the scan above already found every syntax error
    return Error::invalid(std::string("invalid JSON: ") + e.what());
  }
}

}  // namespace sinew

namespace sinew {

void check_file_format(const Json& j, const char* format, int max_version, const char* what) {
  json_object(j, "");
  if (!j.contains("format") || j["format"] != format)
    archive_fail("format", std::string("not ") + what + " (expected \"format\": \"" + format + "\", got " +
                               (j.contains("format") ? describe_json(j["format"]) : std::string("none")) + ")");
  if (j.contains("version")) {
    const int v = json_int(j["version"], "version");
    if (v > max_version)
      archive_fail("version", "written by a newer Sinew (version " + std::to_string(v) + ", this one reads up to " +
                                  std::to_string(max_version) + "): update Sinew to read it");
  }
}

}  // namespace sinew
