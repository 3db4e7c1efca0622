// The robot file (robots/*.json) <-> RobotSpec. Parsing is strict: unknown
// keys, wrong types, non-finite numbers and duplicate keys are errors that name
// the field by its JSON path. Parsing ends with validate_robot, so a returned
// spec is always complete and valid; on any error nothing is returned but the Error.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/atomic_file.hpp"
#include "spec/gait_json.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

namespace {

using Json = nlohmann::ordered_json;  // keeps key order, so files read the way they were written

constexpr const char* kFormat = "sinew-robot";

// internal only: thrown by the readers below, caught in parse_robot_json
struct ParseFailure {
  std::string message;
};

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw ParseFailure{path + ": " + reason};
}

std::string key_path(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string index_path(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// a short description of a JSON value for "got ..." in messages
std::string describe(const Json& v) {
  if (v.is_string()) return "string \"" + v.get<std::string>() + "\"";
  if (v.is_number_float()) return "number " + num(v.get<double>());
  if (v.is_number()) return "number " + v.dump();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return v.type_name();
}

const Json& as_object(const Json& v, const std::string& path) {
  if (!v.is_object()) fail(path, std::string("expected an object, got ") + v.type_name());
  return v;
}

const Json& as_array(const Json& v, const std::string& path) {
  if (!v.is_array()) fail(path, std::string("expected an array, got ") + v.type_name());
  return v;
}

double as_double(const Json& v, const std::string& path) {
  if (!v.is_number()) fail(path, std::string("expected a number, got ") + v.type_name());
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(path, "must be a finite number, got " + num(d) + " (the number is too large)");
  return d;
}

int as_int(const Json& v, const std::string& path) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(INT_MAX)) fail(path, "integer " + v.dump() + " is out of range");
    return static_cast<int>(u);
  }
  if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i > INT_MAX || i < INT_MIN) fail(path, "integer " + v.dump() + " is out of range");
    return static_cast<int>(i);
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    // tolerate 3.0 from tools that write every number as a float
    if (!std::isfinite(d) || d != std::floor(d)) fail(path, "expected an integer, got " + describe(v));
    if (d < INT_MIN || d > INT_MAX) fail(path, "integer " + num(d) + " is out of range");
    return static_cast<int>(d);
  }
  fail(path, std::string("expected an integer, got ") + v.type_name());
}

bool as_bool(const Json& v, const std::string& path) {
  if (!v.is_boolean()) fail(path, std::string("expected true or false, got ") + v.type_name());
  return v.get<bool>();
}

std::string as_string(const Json& v, const std::string& path) {
  if (!v.is_string()) fail(path, std::string("expected a string, got ") + v.type_name());
  return v.get<std::string>();
}

// an object being read: knows its path and which keys it may contain
class Section {
 public:
  Section(const Json& j, std::string path, std::initializer_list<const char*> allowed)
      : Section(j, std::move(path), std::vector<std::string>(allowed.begin(), allowed.end())) {}
  Section(const Json& j, std::string path, const std::vector<std::string>& allowed)
      : j_(as_object(j, path)), path_(std::move(path)) {
    std::string list;
    for (const std::string& k : allowed) list += (list.empty() ? "" : ", ") + k;
    for (const auto& item : j_.items()) {
      bool known = false;
      for (const std::string& k : allowed) known = known || item.key() == k;
      if (!known) fail(key_path(path_, item.key()), "unknown key (expected one of: " + list + ")");
    }
  }

  const std::string& path() const { return path_; }
  std::string sub(const char* key) const { return key_path(path_, key); }
  bool has(const char* key) const { return j_.contains(key); }
  // present and not null
  bool has_value(const char* key) const { return j_.contains(key) && !j_.at(key).is_null(); }

  const Json& required(const char* key) const {
    if (!j_.contains(key)) fail(sub(key), "missing");
    return j_.at(key);
  }
  const Json& at(const char* key) const { return j_.at(key); }

  void read(const char* key, double& out, bool req = false) const {
    if (req || has(key)) out = as_double(req ? required(key) : at(key), sub(key));
  }
  void read(const char* key, int& out, bool req = false) const {
    if (req || has(key)) out = as_int(req ? required(key) : at(key), sub(key));
  }
  void read(const char* key, bool& out, bool req = false) const {
    if (req || has(key)) out = as_bool(req ? required(key) : at(key), sub(key));
  }
  void read(const char* key, std::string& out, bool req = false) const {
    if (req || has(key)) out = as_string(req ? required(key) : at(key), sub(key));
  }

 private:
  const Json& j_;
  std::string path_;
};

// A first pass over the text with nlohmann's SAX interface, tracking the JSON path
// of every value. It finds what the DOM parser cannot report by field: duplicate
// keys (nlohmann silently keeps the last) and numbers too large for a double
// (1e999), and it passes syntax errors through with nlohmann's line and column.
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
      duplicate_ = current_path() + ": duplicate key (each key may appear only once)";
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
  // path of the value being read
  std::string current_path() const {
    std::string p;
    for (const Frame& f : frames_) p = f.is_array ? index_path(p, f.index) : key_path(p, f.key);
    return p;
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
  std::string duplicate_;
  std::string error_;
};

UpAxis parse_up_axis(const Json& v, const std::string& path) {
  const std::string s = as_string(v, path);
  if (s == "y") return UpAxis::kY;
  if (s == "z") return UpAxis::kZ;
  if (s == "x") return UpAxis::kX;
  fail(path, "expected \"x\", \"y\" or \"z\", got \"" + s + "\"");
}

const char* up_axis_name(UpAxis a) {
  switch (a) {
    case UpAxis::kX: return "x";
    case UpAxis::kZ: return "z";
    case UpAxis::kY: break;
  }
  return "y";
}

void parse_body(const Section& root, BodySpec& body) {
  const Section s(root.required("body"), "body", {"tet_mesh", "surface_mesh", "import", "tetrahedralize"});
  const bool tet = s.has("tet_mesh"), surface = s.has("surface_mesh");
  if (tet && surface) fail("body", "expected exactly one of tet_mesh or surface_mesh, got both");
  if (!tet && !surface) fail("body", "expected exactly one of tet_mesh or surface_mesh, got neither");
  if (tet) {
    s.read("tet_mesh", body.tet_mesh_path);
    if (body.tet_mesh_path.empty()) fail(s.sub("tet_mesh"), "must not be empty");
    for (const char* k : {"import", "tetrahedralize"})
      if (s.has(k)) fail(s.sub(k), "only applies to a surface_mesh body (this body is a tet_mesh)");
    return;
  }
  s.read("surface_mesh", body.surface_mesh_path);
  if (body.surface_mesh_path.empty()) fail(s.sub("surface_mesh"), "must not be empty");
  if (s.has("import")) {
    const Section im(s.at("import"), s.sub("import"), {"unit_scale", "up_axis"});
    im.read("unit_scale", body.import_options.unit_scale);
    if (im.has("up_axis")) body.import_options.up_axis = parse_up_axis(im.at("up_axis"), im.sub("up_axis"));
  }
  if (s.has("tetrahedralize")) {
    const Section t(s.at("tetrahedralize"), s.sub("tetrahedralize"),
                    {"max_radius_edge_ratio", "max_volume", "keep_surface"});
    t.read("max_radius_edge_ratio", body.tet_options.max_radius_edge_ratio);
    t.read("max_volume", body.tet_options.max_volume);
    t.read("keep_surface", body.tet_options.keep_surface);
  }
}

CablePoint parse_cable_point(const Json& j, const std::string& path) {
  const Section s(j, path, {"triangle", "barycentric"});
  CablePoint p;
  s.read("triangle", p.triangle, true);
  if (s.has("barycentric")) {
    const Json& b = as_array(s.at("barycentric"), s.sub("barycentric"));
    if (b.size() != 3)
      fail(s.sub("barycentric"), "expected 3 numbers summing to 1, got " + std::to_string(b.size()) + " numbers");
    for (size_t a = 0; a < 3; ++a) p.barycentric[a] = as_double(b[a], index_path(s.sub("barycentric"), a));
  }
  return p;
}

CableSpec parse_cable(const Json& j, const std::string& path) {
  const Section s(j, path, {"name", "stiffness", "assembly_length", "points"});
  CableSpec c;
  s.read("name", c.name, true);
  s.read("stiffness", c.stiffness);
  if (s.has_value("assembly_length")) c.assembly_length = as_double(s.at("assembly_length"), s.sub("assembly_length"));
  const Json& pts = as_array(s.required("points"), s.sub("points"));
  for (size_t i = 0; i < pts.size(); ++i) c.points.push_back(parse_cable_point(pts[i], index_path(s.sub("points"), i)));
  return c;
}

// a controller address: an integer (128) or a hex string ("0x80")
int parse_address(const Json& v, const std::string& path) {
  if (v.is_string()) {
    const std::string t = v.get<std::string>();
    char* end = nullptr;
    const long a = std::strtol(t.c_str(), &end, 0);
    if (t.empty() || *end != '\0' || a < 0 || a > 255)
      fail(path, "expected an address like 128 or \"0x80\", got " + describe(v));
    return static_cast<int>(a);
  }
  return as_int(v, path);
}

void parse_motor_hardware(const Json& j, const std::string& path, MotorHardwareSpec& h) {
  const Section s(j, path, {"address", "channel", "counts_per_revolution", "direction", "max_speed_rpm"});
  if (s.has_value("address")) h.address = parse_address(s.at("address"), s.sub("address"));
  if (s.has_value("channel")) h.channel = as_int(s.at("channel"), s.sub("channel"));
  s.read("counts_per_revolution", h.counts_per_revolution);
  s.read("direction", h.direction);
  s.read("max_speed_rpm", h.max_speed_rpm);
}

MotorSpec parse_motor(const Json& j, const std::string& path) {
  const Section s(j, path,
                  {"name", "cables", "spool_radius", "min_contraction", "max_contraction", "mirror", "hardware"});
  MotorSpec m;
  s.read("name", m.name, true);
  const Json& cables = as_array(s.required("cables"), s.sub("cables"));
  for (size_t i = 0; i < cables.size(); ++i) m.cables.push_back(as_int(cables[i], index_path(s.sub("cables"), i)));
  s.read("spool_radius", m.spool_radius);
  s.read("min_contraction", m.min_contraction);
  s.read("max_contraction", m.max_contraction);
  if (s.has_value("mirror")) {
    m.mirror = as_int(s.at("mirror"), s.sub("mirror"));
    if (m.mirror < 0) fail(s.sub("mirror"), "expected a motor index >= 0 or null, got " + std::to_string(m.mirror));
  }
  if (s.has("hardware")) parse_motor_hardware(s.at("hardware"), s.sub("hardware"), m.hardware);
  return m;
}

// ---------------------------------------------------------------- gaits
// A gait's fields are listed once, in visit_gait_fields (spec/gait_spec.hpp); the
// three visitors below read them, write them and list their keys.

const char* target_type_name(TargetPath::Kind k) {
  switch (k) {
    case TargetPath::Kind::kArc: return "arc";
    case TargetPath::Kind::kPolyline: return "polyline";
    case TargetPath::Kind::kLine: break;
  }
  return "line";
}

const char* control_mode_name(ControlMode m) { return m == ControlMode::kTension ? "tension" : "contraction"; }

// the keys a gait (or a target path of any kind) may contain
struct KeyLister {
  std::vector<std::string> keys;
  template <class T, class... Range>
  void operator()(const char* key, const T&, const Range&...) {
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.emplace_back(key);
  }
};

std::vector<std::string> target_keys() {
  KeyLister l;
  l.keys = {"type"};
  for (auto kind : {TargetPath::Kind::kLine, TargetPath::Kind::kArc, TargetPath::Kind::kPolyline}) {
    TargetPath t;
    t.kind = kind;
    visit_target_fields(l, t);
  }
  return l.keys;
}

// reads the fields present in a gait's object; the ranges are validate_gait's
class GaitReader {
 public:
  GaitReader(const Json& j, const std::string& path, const std::vector<std::string>& keys) : s_(j, path, keys) {}

  void operator()(const char* key, std::string& out) { s_.read(key, out); }
  void operator()(const char* key, int& out, int, int) { s_.read(key, out); }
  void operator()(const char* key, double& out, double, double) { s_.read(key, out); }
  void operator()(const char* key, bool& out) { s_.read(key, out); }
  void operator()(const char* key, bool& out, const char* when_true, const char* when_false) {
    if (!s_.has(key)) return;
    const Json& v = s_.at(key);
    if (v == when_true) out = true;
    else if (v == when_false) out = false;
    else fail(s_.sub(key), std::string("expected \"") + when_true + "\" or \"" + when_false + "\", got " + describe(v));
  }
  void operator()(const char* key, ControlMode& out) {
    if (!s_.has(key)) return;
    const Json& v = s_.at(key);
    if (v == "contraction") out = ControlMode::kContraction;
    else if (v == "tension") out = ControlMode::kTension;
    else fail(s_.sub(key), "expected \"contraction\" or \"tension\", got " + describe(v));
  }
  void operator()(const char* key, TargetPath& out) {
    if (!s_.has(key)) return;
    const Json& t = s_.at(key);
    if (!t.is_object() || !t.contains("type") || !t["type"].is_string())
      fail(s_.sub(key), "expected an object with \"type\": \"line\", \"arc\" or \"polyline\"");
    const std::string type = t["type"].get<std::string>();
    if (type == "line") out.kind = TargetPath::Kind::kLine;
    else if (type == "arc") out.kind = TargetPath::Kind::kArc;
    else if (type == "polyline") out.kind = TargetPath::Kind::kPolyline;
    else fail(key_path(s_.sub(key), "type"), "expected \"line\", \"arc\" or \"polyline\", got \"" + type + "\"");
    GaitReader r(t, s_.sub(key), target_keys());
    visit_target_fields(r, out);
  }
  // [[x, z], ...] [m]
  void operator()(const char* key, std::vector<Eigen::Vector2d>& out) {
    if (!s_.has(key)) return;
    const Json& pts = as_array(s_.at(key), s_.sub(key));
    out.clear();
    for (size_t i = 0; i < pts.size(); ++i) {
      const std::string p = index_path(s_.sub(key), i);
      const Json& q = pts[i];
      if (!q.is_array() || q.size() != 2) fail(p, "expected [x, z] (metres, from the rest COM)");
      out.emplace_back(as_double(q[0], index_path(p, 0)), as_double(q[1], index_path(p, 1)));
    }
  }
  // {"motor name": [values], ...}
  void operator()(const char* key, std::map<std::string, std::vector<double>>& out) {
    if (!s_.has(key)) return;
    const Json& m = s_.at(key);
    if (!m.is_object()) fail(s_.sub(key), "expected an object {\"motor\": [keyframe values], ...}");
    out.clear();
    for (const auto& item : m.items()) {
      const std::string p = key_path(s_.sub(key), item.key());
      const Json& values = as_array(item.value(), p);
      std::vector<double>& v = out[item.key()];
      for (size_t i = 0; i < values.size(); ++i) v.push_back(as_double(values[i], index_path(p, i)));
    }
  }

 private:
  Section s_;
};

class GaitWriter {
 public:
  explicit GaitWriter(Json& j) : j_(j) {}
  void operator()(const char* key, const std::string& v) {
    if (!v.empty()) j_[key] = v;
  }
  void operator()(const char* key, int v, int, int) { j_[key] = v; }
  void operator()(const char* key, double v, double, double) { j_[key] = v; }
  void operator()(const char* key, bool v) { j_[key] = v; }
  void operator()(const char* key, bool v, const char* when_true, const char* when_false) {
    j_[key] = v ? when_true : when_false;
  }
  void operator()(const char* key, ControlMode v) { j_[key] = control_mode_name(v); }
  void operator()(const char* key, const TargetPath& t) {
    Json o = {{"type", target_type_name(t.kind)}};
    GaitWriter w(o);
    visit_target_fields(w, t);
    j_[key] = std::move(o);
  }
  void operator()(const char* key, const std::vector<Eigen::Vector2d>& pts) {
    Json a = Json::array();
    for (const Eigen::Vector2d& p : pts) a.push_back(Json::array({p.x(), p.y()}));
    j_[key] = std::move(a);
  }
  void operator()(const char* key, const std::map<std::string, std::vector<double>>& m) {
    if (!m.empty()) j_[key] = m;
  }

 private:
  Json& j_;
};

GaitSpec parse_gait(const Json& j, const std::string& name, const std::string& path) {
  static const std::vector<std::string> keys = [] {
    KeyLister l;
    const GaitSpec any;
    visit_gait_fields(l, any);
    return l.keys;
  }();
  GaitSpec g;
  g.name = name;
  GaitReader r(j, path, keys);
  visit_gait_fields(r, g);
  if (Status st = validate_gait(g, path); !st) throw ParseFailure{st.error().message};
  return g;
}

void read_gaits(const Section& root, std::map<std::string, GaitSpec>& gaits) {
  const Json& j = as_object(root.at("gaits"), "gaits");
  for (const auto& item : j.items()) gaits[item.key()] = parse_gait(item.value(), item.key(), key_path("gaits", item.key()));
  if (Status st = validate_gaits(gaits); !st) throw ParseFailure{st.error().message};
}

RobotSpec parse_root(const Json& j) {
  if (!j.is_object()) fail("(top level)", std::string("expected a JSON object, got ") + j.type_name());
  // format and version first: a newer file may legitimately contain keys this build does not know
  if (!j.contains("format")) fail("format", "missing (this does not look like a Sinew robot file)");
  const std::string format = as_string(j.at("format"), "format");
  if (format != kFormat) fail("format", std::string("expected \"") + kFormat + "\", got \"" + format + "\"");
  if (!j.contains("version")) fail("version", "missing");
  const int version = as_int(j.at("version"), "version");
  if (version > kRobotFileVersion) {
    fail("version", "this file was written by a newer Sinew (version " + std::to_string(version) +
                        "); this build reads version " + std::to_string(kRobotFileVersion));
  }
  if (version < 1) fail("version", "must be >= 1, got " + std::to_string(version));

  const Section root(j, "", {"format", "version", "name", "description", "body", "material", "motor_mass", "cables",
                             "motors", "markers", "ground", "simulation", "serial", "gaits"});
  RobotSpec spec;
  spec.version = version;
  root.read("name", spec.name, true);
  root.read("description", spec.description);
  parse_body(root, spec.body);

  {
    const Section s(root.required("material"), "material", {"youngs_modulus", "poisson_ratio", "density", "damping"});
    s.read("youngs_modulus", spec.material.youngs_modulus, true);
    s.read("poisson_ratio", spec.material.poisson_ratio, true);
    s.read("density", spec.material.density, true);
    s.read("damping", spec.material.damping);
  }
  if (root.has("motor_mass")) {
    const Section s(root.at("motor_mass"), "motor_mass", {"mass", "nodes", "top_band"});
    s.read("mass", spec.motor_mass.mass);
    if (s.has("nodes")) {
      const Json& nodes = as_array(s.at("nodes"), s.sub("nodes"));
      for (size_t i = 0; i < nodes.size(); ++i)
        spec.motor_mass.nodes.push_back(as_int(nodes[i], index_path(s.sub("nodes"), i)));
    }
    s.read("top_band", spec.motor_mass.top_band);
  }
  {
    const Json& cables = as_array(root.required("cables"), "cables");
    for (size_t i = 0; i < cables.size(); ++i) spec.cables.push_back(parse_cable(cables[i], index_path("cables", i)));
    const Json& motors = as_array(root.required("motors"), "motors");
    for (size_t i = 0; i < motors.size(); ++i) spec.motors.push_back(parse_motor(motors[i], index_path("motors", i)));
  }
  if (root.has("markers")) {
    const Json& markers = as_array(root.at("markers"), "markers");
    for (size_t i = 0; i < markers.size(); ++i) {
      const std::string path = index_path("markers", i);
      const Section s(markers[i], path, {"name", "position"});
      MarkerSpec m;
      s.read("name", m.name, true);
      const Json& p = as_array(s.required("position"), s.sub("position"));
      if (p.size() != 3) fail(s.sub("position"), "expected [x, y, z] in metres, got " + std::to_string(p.size()) + " numbers");
      for (size_t a = 0; a < 3; ++a) m.position[a] = as_double(p[a], index_path(s.sub("position"), a));
      spec.markers.push_back(std::move(m));
    }
  }
  if (root.has("ground")) {
    const Section s(root.at("ground"), "ground",
                    {"enabled", "friction_model", "friction", "coulomb_friction", "coulomb_slip_speed", "stiffness",
                     "incline_deg"});
    s.read("enabled", spec.ground.enabled);
    if (s.has("friction_model")) {
      std::string law;
      s.read("friction_model", law);
      if (law == "paper") spec.ground.friction_model = FrictionModel::kPaper;
      else if (law == "coulomb") spec.ground.friction_model = FrictionModel::kCoulomb;
      else
        fail("ground.friction_model", "expected \"paper\" (viscous, the paper's) or \"coulomb\", got \"" + law + "\"");
    }
    s.read("friction", spec.ground.friction);
    s.read("coulomb_friction", spec.ground.coulomb_friction);
    s.read("coulomb_slip_speed", spec.ground.coulomb_slip_speed);
    s.read("stiffness", spec.ground.stiffness);
    s.read("incline_deg", spec.ground.incline_deg);
  }
  if (root.has("simulation")) {
    const Section s(root.at("simulation"), "simulation",
                    {"time_step", "steps", "gravity", "max_newton_iterations", "newton_tolerance"});
    s.read("time_step", spec.simulation.time_step);
    s.read("steps", spec.simulation.steps);
    s.read("gravity", spec.simulation.gravity);
    s.read("max_newton_iterations", spec.simulation.max_newton_iterations);
    s.read("newton_tolerance", spec.simulation.newton_tolerance);
  }
  if (root.has("serial")) {
    const Section s(root.at("serial"), "serial", {"port", "baud", "timeout"});
    s.read("port", spec.serial.port);
    s.read("baud", spec.serial.baud);
    s.read("timeout", spec.serial.timeout);
  }
  if (root.has("gaits")) read_gaits(root, spec.gaits);
  return spec;
}

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r\n") == std::string::npos; }

}  // namespace

namespace {
Result<RobotSpec> parse_robot(const std::string& json_text, bool validate);
}  // namespace

Result<RobotSpec> parse_robot_json(const std::string& json_text) { return parse_robot(json_text, true); }
Result<RobotSpec> parse_robot_json_draft(const std::string& json_text) { return parse_robot(json_text, false); }

namespace {
Result<RobotSpec> parse_robot(const std::string& json_text, bool validate) {
  if (blank(json_text)) return Error::invalid("the robot file is empty (expected a JSON object)");
  Scanner scanner(json_text);
  Json::sax_parse(json_text, &scanner);
  if (const std::string problem = scanner.problem(); !problem.empty()) return Error::invalid(problem);
  Json j;
  try {
    j = Json::parse(json_text);
  } catch (const Json::exception& e) {  // the scan above already found every syntax error
    return Error::invalid(std::string("invalid JSON: ") + e.what());
  }

  RobotSpec spec;
  try {
    spec = parse_root(j);
  } catch (const ParseFailure& f) {
    return Error::invalid(f.message);
  } catch (const Json::exception& e) {  // should not happen: every access is checked first
    return Error{ErrorCode::kInternal, std::string("reading the robot file: ") + e.what()};
  }
  if (!validate) return spec;
  if (Status v = validate_robot(spec); !v.ok()) return v.error();
  return spec;
}
}  // namespace

std::string robot_to_json(const RobotSpec& spec) {
  Json j;
  j["format"] = kFormat;
  j["version"] = kRobotFileVersion;
  j["name"] = spec.name;
  j["description"] = spec.description;

  Json body = Json::object();
  if (!spec.body.tet_mesh_path.empty()) body["tet_mesh"] = spec.body.tet_mesh_path;
  if (!spec.body.surface_mesh_path.empty() || spec.body.tet_mesh_path.empty()) {
    body["surface_mesh"] = spec.body.surface_mesh_path;
    body["import"] = {{"unit_scale", spec.body.import_options.unit_scale},
                      {"up_axis", up_axis_name(spec.body.import_options.up_axis)}};
    body["tetrahedralize"] = {{"max_radius_edge_ratio", spec.body.tet_options.max_radius_edge_ratio},
                              {"max_volume", spec.body.tet_options.max_volume},
                              {"keep_surface", spec.body.tet_options.keep_surface}};
  }
  j["body"] = std::move(body);

  j["material"] = {{"youngs_modulus", spec.material.youngs_modulus},
                   {"poisson_ratio", spec.material.poisson_ratio},
                   {"density", spec.material.density}};
  if (spec.material.damping != 0) j["material"]["damping"] = spec.material.damping;
  j["motor_mass"] = {{"mass", spec.motor_mass.mass},
                     {"nodes", spec.motor_mass.nodes},
                     {"top_band", spec.motor_mass.top_band}};

  Json cables = Json::array();
  for (const CableSpec& c : spec.cables) {
    Json jc;
    jc["name"] = c.name;
    jc["stiffness"] = c.stiffness;
    if (c.assembly_length) jc["assembly_length"] = *c.assembly_length;
    Json pts = Json::array();
    for (const CablePoint& p : c.points)
      pts.push_back(Json{{"triangle", p.triangle},
                          {"barycentric", Json::array({p.barycentric[0], p.barycentric[1], p.barycentric[2]})}});
    jc["points"] = std::move(pts);
    cables.push_back(std::move(jc));
  }
  j["cables"] = std::move(cables);

  Json motors = Json::array();
  for (const MotorSpec& m : spec.motors) {
    Json jm;
    jm["name"] = m.name;
    jm["cables"] = m.cables;
    jm["spool_radius"] = m.spool_radius;
    jm["min_contraction"] = m.min_contraction;
    jm["max_contraction"] = m.max_contraction;
    jm["mirror"] = m.mirror >= 0 ? Json(m.mirror) : Json(nullptr);
    // the paper's hardware is the default: written only when it differs, so files stay short
    if (!(m.hardware == MotorHardwareSpec{})) {
      const size_t i = motors.size();
      jm["hardware"] = {{"address", motor_address(spec, i)},
                        {"channel", motor_channel(spec, i)},
                        {"counts_per_revolution", m.hardware.counts_per_revolution},
                        {"direction", m.hardware.direction},
                        {"max_speed_rpm", m.hardware.max_speed_rpm}};
    }
    motors.push_back(std::move(jm));
  }
  j["motors"] = std::move(motors);
  if (!spec.markers.empty()) {
    Json markers = Json::array();
    for (const MarkerSpec& m : spec.markers)
      markers.push_back(Json{{"name", m.name}, {"position", Json::array({m.position[0], m.position[1], m.position[2]})}});
    j["markers"] = std::move(markers);
  }

  j["ground"] = {{"enabled", spec.ground.enabled},
                 {"friction_model", spec.ground.friction_model == FrictionModel::kCoulomb ? "coulomb" : "paper"},
                 {"friction", spec.ground.friction},
                 {"coulomb_friction", spec.ground.coulomb_friction},
                 {"coulomb_slip_speed", spec.ground.coulomb_slip_speed},
                 {"stiffness", spec.ground.stiffness},
                 {"incline_deg", spec.ground.incline_deg}};
  j["simulation"] = {{"time_step", spec.simulation.time_step},
                     {"steps", spec.simulation.steps},
                     {"gravity", spec.simulation.gravity},
                     {"max_newton_iterations", spec.simulation.max_newton_iterations},
                     {"newton_tolerance", spec.simulation.newton_tolerance}};

  if (!(spec.serial == SerialSpec{}))
    j["serial"] = {{"port", spec.serial.port}, {"baud", spec.serial.baud}, {"timeout", spec.serial.timeout}};

  Json gaits = Json::object();
  for (const auto& [name, gait] : spec.gaits) gaits[name] = gait_to_json(gait);
  j["gaits"] = std::move(gaits);

  return j.dump(2) + "\n";
}

Json gait_to_json(const GaitSpec& gait) {
  Json j = Json::object();
  GaitWriter w(j);
  visit_gait_fields(w, gait);
  return j;
}

Result<GaitSpec> gait_from_json(const Json& j, const std::string& name, const std::string& path) {
  try {
    return parse_gait(j, name, path);
  } catch (const ParseFailure& f) {
    return Error::invalid(f.message);
  }
}

Result<RobotSpec> load_robot(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // other failures (permissions) are reported by read_file
  if (st.type() == fs::file_type::not_found) return Error::io("robot file '" + path + "' does not exist");
  if (fs::is_directory(st)) return Error::io("'" + path + "' is a folder, not a robot file");

  Result<std::string> text = read_file(path);
  if (!text.ok()) return Error::io("cannot read robot file: " + text.error().message);
  if (blank(*text)) return Error::invalid("robot file '" + path + "' is empty (expected a Sinew robot JSON file)");

  Result<RobotSpec> spec = parse_robot_json(*text);
  if (!spec.ok()) return Error{spec.error().code, path + ": " + spec.error().message};

  std::string dir = fs::path(path).parent_path().string();
  spec->base_dir = dir.empty() ? "." : dir;
  return spec;
}

Status save_robot(const std::string& path, const RobotSpec& spec) {
  // never write a file that could not be loaded back
  if (Status v = validate_robot(spec); !v.ok())
    return Error::invalid("not saving '" + path + "': " + v.error().message);
  return write_file_atomic(path, robot_to_json(spec));
}

}  // namespace sinew
