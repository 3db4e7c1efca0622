// Over 400 lines because the sweep file has its own JSON reader here; it moves onto field
// lists and the JSON archive (common/json_archive.hpp) next, as the robot file did.
#include "sweep/sweep_spec.hpp"


#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <set>

#include "calib/calibrate.hpp"
#include "common/atomic_file.hpp"
#include "common/field.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

namespace fs = std::filesystem;

namespace {

// internal: thrown by the readers below, caught in parse_sweep_json
struct SweepFailure {
  std::string message;
};

[[noreturn]] void fail(const std::string& where, const std::string& why) { throw SweepFailure{where + ": " + why}; }

std::string type_of(const SweepJson& v) {
  if (v.is_number()) return "number " + v.dump();
  if (v.is_string()) return "string " + v.dump();
  return v.type_name();
}

// an object whose keys must be among `allowed`
void check_keys(const SweepJson& j, const std::string& where, std::initializer_list<const char*> allowed) {
  if (!j.is_object()) fail(where, std::string("expected an object, got ") + type_of(j));
  std::string list;
  for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
  for (const auto& item : j.items()) {
    bool known = false;
    for (const char* k : allowed) known = known || item.key() == k;
    if (!known) fail(where.empty() ? item.key() : where + "." + item.key(), "unknown key (expected one of: " + list + ")");
  }
}

double number(const SweepJson& v, const std::string& where) {
  if (!v.is_number()) fail(where, "expected a number, got " + type_of(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(where, "must be finite");
  return d;
}

int integer(const SweepJson& v, const std::string& where, int lo, int hi) {
  const double d = number(v, where);
  if (d != std::floor(d)) fail(where, "expected an integer, got " + v.dump());
  if (d < lo || d > hi) fail(where, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump());
  return static_cast<int>(d);
}

std::string string(const SweepJson& v, const std::string& where) {
  if (!v.is_string()) fail(where, "expected a string, got " + type_of(v));
  return v.get<std::string>();
}

// a path relative to the sweep file, made absolute; the file must exist
std::string input_file(const SweepJson& v, const std::string& where, const std::string& base_dir) {
  const std::string s = string(v, where);
  if (s.empty()) fail(where, "must not be empty");
  fs::path p(s);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  std::error_code ec;
  const fs::path abs = fs::weakly_canonical(p, ec);
  if (ec || !fs::is_regular_file(abs, ec))
    fail(where, "'" + s + "' not found (looked for " + p.string() + "; paths are relative to the sweep file)");
  return abs.string();
}

SweepTaskSpec parse_task(const SweepJson& j, const std::string& base_dir) {
  if (!j.is_object() || !j.contains("kind")) fail("task", "expected an object with \"kind\": \"optimize\", \"simulate\" or \"calibrate\"");
  const std::string kind = string(j["kind"], "task.kind");
  SweepTaskSpec t;
  if (kind == "optimize") {
    check_keys(j, "task", {"kind", "gait", "iterations", "method", "warm_start"});
    t.kind = SweepTaskKind::kOptimize;
    if (!j.contains("gait")) fail("task.gait", "missing (the gait to optimize, by its name in the robot file)");
    t.gait = string(j["gait"], "task.gait");
    if (j.contains("iterations")) t.iterations = integer(j["iterations"], "task.iterations", 0, 10000);
    if (j.contains("method")) {
      t.method = string(j["method"], "task.method");
      if (t.method != "gauss-newton" && t.method != "lbfgs")
        fail("task.method", "expected \"gauss-newton\" or \"lbfgs\", got \"" + t.method + "\"");
    }
    if (j.contains("warm_start")) t.warm_start = input_file(j["warm_start"], "task.warm_start", base_dir);
  } else if (kind == "simulate") {
    check_keys(j, "task", {"kind", "controls", "steps", "settle"});
    t.kind = SweepTaskKind::kSimulate;
    if (j.contains("controls")) t.controls = input_file(j["controls"], "task.controls", base_dir);
    if (j.contains("steps")) t.steps = integer(j["steps"], "task.steps", 1, 100000000);
    if (j.contains("settle")) {
      if (!j["settle"].is_boolean()) fail("task.settle", "expected true or false");
      t.settle = j["settle"].get<bool>();
    }
  } else if (kind == "calibrate") {
    check_keys(j, "task", {"kind", "tracking", "controls", "fit", "align", "time_offset", "iterations"});
    t.kind = SweepTaskKind::kCalibrate;
    if (!j.contains("tracking")) fail("task.tracking", "missing (the tracking file the fit follows)");
    t.tracking = input_file(j["tracking"], "task.tracking", base_dir);
    if (!j.contains("controls")) fail("task.controls", "missing (the controls that were played: a result or controls file)");
    t.controls = input_file(j["controls"], "task.controls", base_dir);
    if (!j.contains("fit")) fail("task.fit", "missing (the parameters to fit, e.g. \"youngs_modulus,friction\")");
    t.fit = string(j["fit"], "task.fit");
    if (auto f = parse_parameter_list(t.fit); !f) fail("task.fit", f.error().message);
    if (j.contains("align")) {
      const std::string a = string(j["align"], "task.align");
      if (a != "rigid" && a != "none") fail("task.align", "expected \"rigid\" or \"none\", got \"" + a + "\"");
      t.align_rigid = a == "rigid";
    }
    if (j.contains("time_offset")) t.time_offset = number(j["time_offset"], "task.time_offset");
    if (j.contains("iterations")) t.iterations = integer(j["iterations"], "task.iterations", 1, 1000);
  } else {
    fail("task.kind", "expected \"optimize\", \"simulate\" or \"calibrate\", got \"" + kind + "\"");
  }
  return t;
}

SweepParameter parse_parameter(const SweepJson& j, const std::string& where) {
  check_keys(j, where, {"path", "values", "range", "n", "scale", "integer"});
  SweepParameter p;
  if (!j.contains("path")) fail(where + ".path", "missing (a robot-file field, e.g. \"material.youngs_modulus\")");
  auto path = parse_field_path(string(j["path"], where + ".path"));
  if (!path) fail(where + ".path", path.error().message);
  p.path = *path;
  const bool has_values = j.contains("values"), has_range = j.contains("range");
  if (has_values == has_range) fail(where, "give exactly one of \"values\" (a list) or \"range\" ([lo, hi] with \"n\")");
  if (j.contains("integer")) {
    if (!j["integer"].is_boolean()) fail(where + ".integer", "expected true or false");
    p.integer = j["integer"].get<bool>();
  }
  if (has_values) {
    for (const char* k : {"n", "scale"})
      if (j.contains(k)) fail(where + "." + k, "only applies to a \"range\"");
    const SweepJson& v = j["values"];
    if (!v.is_array() || v.empty()) fail(where + ".values", "expected a non-empty list of values");
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string w = where + ".values[" + std::to_string(i) + "]";
      if (v[i].is_number()) number(v[i], w);
      else if (!v[i].is_string() && !v[i].is_boolean())
        fail(w, "expected a number, a string or true/false, got " + std::string(v[i].type_name()));
      p.values.push_back(p.integer && v[i].is_number() ? SweepJson(std::llround(v[i].get<double>())) : v[i]);
    }
    return p;
  }
  p.has_range = true;
  const SweepJson& r = j["range"];
  if (!r.is_array() || r.size() != 2) fail(where + ".range", "expected [lo, hi]");
  p.lo = number(r[0], where + ".range[0]");
  p.hi = number(r[1], where + ".range[1]");
  if (!(p.lo < p.hi)) fail(where + ".range", "expected lo < hi, got [" + r[0].dump() + ", " + r[1].dump() + "]");
  if (j.contains("n")) p.n = integer(j["n"], where + ".n", 1, 100000);
  if (j.contains("scale")) {
    const std::string s = string(j["scale"], where + ".scale");
    if (s != "linear" && s != "log") fail(where + ".scale", "expected \"linear\" or \"log\", got \"" + s + "\"");
    p.log_scale = s == "log";
    if (p.log_scale && !(p.lo > 0)) fail(where + ".range", "a log scale needs lo > 0");
  }
  return p;
}

SweepJson range_value(const SweepParameter& p, double t) {
  double v = p.log_scale ? std::exp(std::log(p.lo) + t * (std::log(p.hi) - std::log(p.lo))) : p.lo + t * (p.hi - p.lo);
  if (t >= 1) v = p.hi;  // exact ends, no round-off
  if (t <= 0) v = p.lo;
  if (p.integer) return SweepJson(std::llround(v));
  return SweepJson(v);
}

}  // namespace

// ---------------------------------------------------------------- field paths

Result<FieldPath> parse_field_path(const std::string& text) {
  FieldPath p;
  p.text = text;
  size_t i = 0;
  const auto bad = [&](const std::string& why) {
    return Error::invalid("'" + text + "' is not a field path (" + why +
                          "; write keys joined by '.', an array element as [i], every element as [*], e.g. "
                          "motors[*].spool_radius)");
  };
  if (text.empty()) return bad("it is empty");
  while (i < text.size()) {
    size_t j = i;
    while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_' || text[j] == '-')) ++j;
    if (j == i) return bad("a key is missing at character " + std::to_string(i + 1));
    p.steps.push_back({FieldPath::Step::Kind::kKey, text.substr(i, j - i), 0});
    i = j;
    while (i < text.size() && text[i] == '[') {
      const size_t close = text.find(']', i);
      if (close == std::string::npos) return bad("an unclosed '['");
      const std::string inside = text.substr(i + 1, close - i - 1);
      if (inside == "*") {
        p.steps.push_back({FieldPath::Step::Kind::kEvery, "", 0});
      } else {
        if (inside.empty() || inside.size() > 6 ||
            !std::all_of(inside.begin(), inside.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
          return bad("'[" + inside + "]' is neither an index nor [*]");
        p.steps.push_back({FieldPath::Step::Kind::kIndex, "", static_cast<size_t>(std::stoul(inside))});
      }
      i = close + 1;
    }
    if (i == text.size()) break;
    if (text[i] != '.') return bad(std::string("unexpected '") + text[i] + "' at character " + std::to_string(i + 1));
    ++i;
    if (i == text.size()) return bad("it ends with '.'");
  }
  if (p.steps.back().kind != FieldPath::Step::Kind::kKey) return bad("it must end with a key, not an array element");
  return p;
}

namespace {

// walks the path from step `s` below `node` (whose path so far is `at`)
void set_at(SweepJson& node, const FieldPath& path, size_t s, const SweepJson& value, const std::string& at) {
  const FieldPath::Step& step = path.steps[s];
  const bool last = s + 1 == path.steps.size();
  switch (step.kind) {
    case FieldPath::Step::Kind::kKey: {
      const std::string here = at.empty() ? step.key : at + "." + step.key;
      if (!node.is_object()) fail(path.text, "'" + at + "' is " + std::string(node.type_name()) + ", not an object, so it has no key '" + step.key + "'");
      if (last) {
        // an absent last key is a field left at its default; the robot reader judges it
        node[step.key] = value;
        return;
      }
      if (!node.contains(step.key)) {
        std::string keys;
        for (const auto& item : node.items()) keys += (keys.empty() ? "" : ", ") + item.key();
        fail(path.text, "the robot file has no '" + here + "' (" + (at.empty() ? "the top level" : "'" + at + "'") +
                            " has: " + (keys.empty() ? "nothing" : keys) + ")");
      }
      set_at(node[step.key], path, s + 1, value, here);
      return;
    }
    case FieldPath::Step::Kind::kIndex:
    case FieldPath::Step::Kind::kEvery: {
      if (!node.is_array()) fail(path.text, "'" + at + "' is " + std::string(node.type_name()) + ", not an array");
      if (step.kind == FieldPath::Step::Kind::kIndex) {
        if (step.index >= node.size())
          fail(path.text, "'" + at + "' has " + std::to_string(node.size()) + " elements, so [" +
                              std::to_string(step.index) + "] does not exist");
        set_at(node[step.index], path, s + 1, value, at + "[" + std::to_string(step.index) + "]");
        return;
      }
      if (node.empty()) fail(path.text, "'" + at + "' is empty, so [*] names nothing");
      for (size_t i = 0; i < node.size(); ++i) set_at(node[i], path, s + 1, value, at + "[" + std::to_string(i) + "]");
      return;
    }
  }
}

}  // namespace

Status set_field(SweepJson& doc, const FieldPath& path, const SweepJson& value, const std::string& where) {
  try {
    set_at(doc, path, 0, value, "");
  } catch (const SweepFailure& f) {
    return Error::invalid(where + ": " + f.message);
  }
  return ok_status();
}

// ---------------------------------------------------------------- parameters and designs

std::vector<SweepJson> SweepParameter::levels() const {
  if (!has_range) return values;
  std::vector<SweepJson> out;
  for (int i = 0; i < n; ++i) out.push_back(range_value(*this, n == 1 ? 0.0 : static_cast<double>(i) / (n - 1)));
  return out;
}

SweepJson SweepParameter::sample(double u) const {
  if (has_range) return range_value(*this, u);
  const size_t i = std::min(values.size() - 1, static_cast<size_t>(u * static_cast<double>(values.size())));
  return values[i];
}

unsigned long long SplitMix64::next() {
  unsigned long long z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double SplitMix64::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

size_t SplitMix64::below(size_t n) {
  // rejection sampling: no modulo bias
  const unsigned long long limit = ~0ULL - (~0ULL % n);
  unsigned long long x;
  do x = next(); while (x >= limit);
  return static_cast<size_t>(x % n);
}

Result<SweepSpec> parse_sweep_json(const std::string& text, const std::string& base_dir, const std::string& source) {
  SweepJson j;
  try {
    j = SweepJson::parse(text);
  } catch (const std::exception& e) {
    return Error::invalid(source + ": not valid JSON (" + e.what() + ")");
  }
  SweepSpec spec;
  spec.source_path = source;
  spec.text_json = j;
  try {
    check_keys(j, "", {"format", "robot", "task", "design", "parameters"});
    if (j.contains("format") && j["format"] != "sinew-sweep") fail("format", "expected \"sinew-sweep\"");
    if (!j.contains("robot")) fail("robot", "missing (the base robot file, relative to the sweep file)");
    spec.robot_path = input_file(j["robot"], "robot", base_dir);
    if (!j.contains("task")) fail("task", "missing (e.g. {\"kind\": \"optimize\", \"gait\": \"walk\"})");
    spec.task = parse_task(j["task"], base_dir);

    const SweepJson design = j.value("design", SweepJson("grid"));
    if (design.is_string()) {
      const std::string d = design.get<std::string>();
      if (d == "grid") spec.design = SweepDesign::kGrid;
      else if (d == "zip") spec.design = SweepDesign::kZip;
      else fail("design", "expected \"grid\", \"zip\" or {\"latin_hypercube\": n, \"seed\": s}, got \"" + d + "\"");
    } else if (design.is_object()) {
      check_keys(design, "design", {"latin_hypercube", "seed"});
      if (!design.contains("latin_hypercube")) fail("design.latin_hypercube", "missing (the number of samples)");
      spec.design = SweepDesign::kLatinHypercube;
      spec.samples = integer(design["latin_hypercube"], "design.latin_hypercube", 1, 100000);
      if (design.contains("seed")) spec.seed = static_cast<unsigned long long>(integer(design["seed"], "design.seed", 0, 2147483647));
    } else {
      fail("design", "expected \"grid\", \"zip\" or {\"latin_hypercube\": n, \"seed\": s}");
    }

    if (!j.contains("parameters") || !j["parameters"].is_array() || j["parameters"].empty())
      fail("parameters", "expected a non-empty list of {\"path\", \"values\" | \"range\"}");
    std::set<std::string> seen;
    for (size_t i = 0; i < j["parameters"].size(); ++i) {
      const std::string where = "parameters[" + std::to_string(i) + "]";
      SweepParameter p = parse_parameter(j["parameters"][i], where);
      if (!seen.insert(p.path.text).second) fail(where + ".path", "'" + p.path.text + "' is swept twice");
      if (spec.design != SweepDesign::kLatinHypercube && p.has_range && p.n < 1)
        fail(where + ".n", "missing: a " + std::string(spec.design == SweepDesign::kGrid ? "grid" : "zip") +
                               " needs the number of points of a range");
      if (spec.design == SweepDesign::kLatinHypercube && p.n != 0)
        fail(where + ".n", "a latin hypercube samples ranges itself: give the number of samples in design.latin_hypercube");
      spec.parameters.push_back(std::move(p));
    }
    if (spec.design == SweepDesign::kZip) {
      const size_t n = spec.parameters[0].levels().size();
      for (size_t i = 1; i < spec.parameters.size(); ++i)
        if (spec.parameters[i].levels().size() != n)
          fail("parameters[" + std::to_string(i) + "]", "a zip pairs the lists element by element, so every parameter needs " +
                                                            std::to_string(n) + " values (as parameters[0]), got " +
                                                            std::to_string(spec.parameters[i].levels().size()));
    }
    size_t tasks = 1;
    if (spec.design == SweepDesign::kGrid)
      for (const auto& p : spec.parameters) tasks *= p.levels().size();
    if (tasks > 1000000) fail("parameters", "the grid has " + std::to_string(tasks) + " tasks (more than a million)");
  } catch (const SweepFailure& f) {
    return Error::invalid(source + ": " + f.message);
  }
  return spec;
}

Result<SweepSpec> load_sweep(const std::string& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  const std::string dir = fs::path(path).parent_path().string();
  return parse_sweep_json(*text, dir.empty() ? "." : dir, path);
}

std::vector<SweepPoint> expand_sweep(const SweepSpec& spec) {
  std::vector<SweepPoint> points;
  const size_t np = spec.parameters.size();
  std::vector<std::vector<SweepJson>> levels;
  for (const auto& p : spec.parameters) levels.push_back(p.levels());
  switch (spec.design) {
    case SweepDesign::kGrid: {
      // an odometer over the levels, the last parameter turning fastest
      std::vector<size_t> at(np, 0);
      for (bool more = true; more;) {
        SweepPoint pt;
        pt.index = static_cast<int>(points.size());
        for (size_t i = 0; i < np; ++i) pt.values.push_back(levels[i][at[i]]);
        points.push_back(std::move(pt));
        more = false;
        for (size_t i = np; i-- > 0;) {
          if (++at[i] < levels[i].size()) {
            more = true;
            break;
          }
          at[i] = 0;
        }
      }
      break;
    }
    case SweepDesign::kZip:
      for (size_t k = 0; k < levels[0].size(); ++k) {
        SweepPoint pt;
        pt.index = static_cast<int>(k);
        for (size_t i = 0; i < np; ++i) pt.values.push_back(levels[i][k]);
        points.push_back(std::move(pt));
      }
      break;
    case SweepDesign::kLatinHypercube: {
      // per parameter: a random permutation of the n strata, a random point in each
      const size_t n = static_cast<size_t>(spec.samples);
      SplitMix64 rng(spec.seed);
      std::vector<std::vector<double>> u(np, std::vector<double>(n));
      for (size_t i = 0; i < np; ++i) {
        std::vector<size_t> perm(n);
        std::iota(perm.begin(), perm.end(), size_t{0});
        for (size_t k = n; k > 1; --k) std::swap(perm[k - 1], perm[rng.below(k)]);  // Fisher-Yates
        for (size_t k = 0; k < n; ++k) u[i][k] = (static_cast<double>(perm[k]) + rng.uniform()) / static_cast<double>(n);
      }
      for (size_t k = 0; k < n; ++k) {
        SweepPoint pt;
        pt.index = static_cast<int>(k);
        for (size_t i = 0; i < np; ++i) pt.values.push_back(spec.parameters[i].sample(u[i][k]));
        points.push_back(std::move(pt));
      }
      break;
    }
  }
  return points;
}

Result<SweepJson> robot_for_task(const SweepSpec& spec, const SweepJson& base_robot, const SweepPoint& point) {
  SweepJson robot = base_robot;
  const std::string task = "task " + std::to_string(point.index);
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    const std::string where = spec.source_path + ": " + task + ", parameters[" + std::to_string(i) + "] = " +
                              sweep_value_text(point.values[i]);
    if (Status st = set_field(robot, spec.parameters[i].path, point.values[i], where); !st) return st.error();
  }
  // the strict robot reader judges every value: unknown keys, types, ranges, cross references
  auto parsed = parse_robot_json(robot.dump());
  if (!parsed) {
    std::string values;
    for (size_t i = 0; i < spec.parameters.size(); ++i)
      values += (values.empty() ? "" : ", ") + spec.parameters[i].path.text + " = " + sweep_value_text(point.values[i]);
    return Error::invalid(spec.source_path + ": " + task + " (" + values + ") makes an invalid robot file: " +
                          parsed.error().message);
  }
  if (spec.task.kind == SweepTaskKind::kOptimize && !parsed->gaits.count(spec.task.gait)) {
    std::string names;
    for (const auto& [n, g] : parsed->gaits) names += (names.empty() ? "" : ", ") + n;
    return Error::invalid(spec.source_path + ": task.gait: the robot file has no gait named '" + spec.task.gait +
                          "' (it has: " + (names.empty() ? "none" : names) + ")");
  }
  return robot;
}

std::string sweep_value_text(const SweepJson& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) return format_number(v.get<double>());
  return v.dump();
}

}  // namespace sinew
