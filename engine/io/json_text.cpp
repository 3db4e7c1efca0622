#include "io/json_text.hpp"

#include <algorithm>
#include <string_view>

namespace sinew {

namespace {

bool scalar(const Json& v) { return !v.is_structured(); }
bool flat_array(const Json& v) { return v.is_array() && std::all_of(v.begin(), v.end(), scalar); }
bool record(const Json& v) {
  if (scalar(v) || flat_array(v)) return true;
  return v.is_object() && std::all_of(v.begin(), v.end(), [](const Json& x) { return scalar(x) || flat_array(x); });
}

// strings keep what they hold; bytes that are not UTF-8 (a robot path on a filesystem that
// allows them) become U+FFFD rather than failing the write of a finished simulation
void append_scalar(std::string& out, const Json& v) { out += v.dump(-1, ' ', false, Json::error_handler_t::replace); }

void append_inline(std::string& out, const Json& v) {
  if (scalar(v)) return append_scalar(out, v);
  const bool object = v.is_object();
  out += object ? '{' : '[';
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ", ";
    first = false;
    if (object) {
      append_scalar(out, Json(it.key()));
      out += ": ";
    }
    append_inline(out, *it);
  }
  out += object ? '}' : ']';
}

void append_value(std::string& out, const Json& v, int indent, bool top) {
  if ((!top && record(v)) || v.empty() || scalar(v)) return append_inline(out, v);
  const bool object = v.is_object();
  const std::string inner(static_cast<size_t>(indent + 2), ' ');
  out += object ? "{\n" : "[\n";
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += inner;
    if (object) {
      append_scalar(out, Json(it.key()));
      out += ": ";
    }
    append_value(out, *it, indent + 2, false);
  }
  out += '\n';
  out.append(static_cast<size_t>(indent), ' ');
  out += object ? '}' : ']';
}

}  // namespace

Result<Json> parse_file_json(const std::string& text, const std::string& source, const std::string& shape) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return Error::invalid(source + ": the file is empty; " + shape);
  Result<Json> j = parse_json_text(text, source);
  if (j) return j;
  const std::string& m = j.error().message;
  constexpr std::string_view kSyntax = "invalid JSON: ";
  if (m.rfind(kSyntax, 0) == 0)
    return Error::invalid(source + ": not valid JSON (" + m.substr(kSyntax.size()) + "); " + shape);
  return Error::invalid(source + ": " + m);
}

std::string json_with_records_on_lines(const Json& j) {
  std::string out;
  append_value(out, j, 0, true);
  out += '\n';
  return out;
}

}  // namespace sinew
