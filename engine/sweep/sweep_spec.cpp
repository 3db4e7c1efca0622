// The sweep file (sweep/sweep_spec.hpp): read through its field lists and the JSON archive,
// then check_sweep, which relates fields to each other; the field paths a sweep sets in a
// robot file; and the designs that turn the parameters into tasks.
#include "sweep/sweep_spec.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <set>
#include <utility>

#include "common/atomic_file.hpp"
#include "model/parameters.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "sinew-sweep";

// a path relative to the sweep file, made absolute; the file must exist
std::string input_file(const std::string& s, const std::string& where, const std::string& base_dir) {
  fs::path p(s);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  std::error_code ec;
  const fs::path abs = fs::weakly_canonical(p, ec);
  if (ec || !fs::is_regular_file(abs, ec))
    archive_fail(where, "'" + s + "' not found (looked for " + p.string() + "; paths are relative to the sweep file)");
  return abs.string();
}

// what a kind needs beyond the fields that apply to it, and its input files made absolute
void check_task(SweepTaskSpec& t, const std::string& at, const std::string& base_dir) {
  const auto need = [&at](const std::string& value, const char* key, const char* what) {
    if (value.empty()) archive_fail(json_key_path(at, key), std::string("missing (") + what + ")");
  };
  switch (t.kind) {
    case SweepTaskKind::kOptimize:
      need(t.gait, "gait", "the gait to optimize, by its name in the robot file");
      if (t.method != "gauss-newton" && t.method != "lbfgs")
        archive_fail(json_key_path(at, "method"), "expected \"gauss-newton\" or \"lbfgs\", got \"" + t.method + "\"");
      break;
    case SweepTaskKind::kSimulate: break;
    case SweepTaskKind::kCalibrate:
      need(t.tracking, "tracking", "the tracking file the fit follows");
      need(t.controls, "controls", "the controls that were played: a result or controls file");
      need(t.fit, "fit", "the parameters to fit, e.g. \"youngs_modulus,friction\"");
      if (auto f = parse_parameter_list(t.fit); !f) archive_fail(json_key_path(at, "fit"), f.error().message);
      break;
  }
  const std::pair<std::string*, const char*> inputs[] = {
      {&t.warm_start, "warm_start"}, {&t.controls, "controls"}, {&t.tracking, "tracking"}};
  for (const auto& [file, key] : inputs)
    if (!file->empty()) *file = input_file(*file, json_key_path(at, key), base_dir);
}

// values xor range, the values' types (integers rounded) and what the design needs of a range
void check_parameter(SweepParameter& p, const std::string& at, SweepDesign design) {
  if (p.values.has_value() == p.range.has_value())
    archive_fail(at, "give exactly one of \"values\" (a list) or \"range\" ([lo, hi] with \"n\")");
  if (p.values) {
    const std::string values = json_key_path(at, "values");
    if (p.values->empty()) archive_fail(values, "expected a non-empty list of values");
    for (size_t i = 0; i < p.values->size(); ++i) {
      Json& v = (*p.values)[i];
      if (v.is_number() && p.integer) v = Json(std::llround(v.get<double>()));
      else if (!v.is_number() && !v.is_string() && !v.is_boolean())
        archive_fail(json_index_path(values, i), std::string("expected a number, a string or true/false, got ") + v.type_name());
    }
    return;
  }
  const auto [lo, hi] = *p.range;
  const std::string range = json_key_path(at, "range");
  if (!(lo < hi)) archive_fail(range, "expected lo < hi, got [" + format_number(lo) + ", " + format_number(hi) + "]");
  if (p.log_scale && !(lo > 0)) archive_fail(range, "a log scale needs lo > 0");
  if (design != SweepDesign::kLatinHypercube && p.n < 1)
    archive_fail(json_key_path(at, "n"), std::string("missing: a ") + (design == SweepDesign::kGrid ? "grid" : "zip") +
                                             " needs the number of points of a range");
  if (design == SweepDesign::kLatinHypercube && p.n != 0)
    archive_fail(json_key_path(at, "n"),
                 "a latin hypercube samples ranges itself: give the number of samples in design.latin_hypercube");
}

Json range_value(const SweepParameter& p, double t) {
  const double lo = (*p.range)[0], hi = (*p.range)[1];
  double v = p.log_scale ? std::exp(std::log(lo) + t * (std::log(hi) - std::log(lo))) : lo + t * (hi - lo);
  if (t >= 1) v = hi;  // exact ends, no round-off
  if (t <= 0) v = lo;
  return p.integer ? Json(std::llround(v)) : Json(v);
}

}  // namespace

void archive_read(const Json& j, const std::string& path, SweepDesignSpec& out) {
  if (j.is_object()) {
    out.kind = SweepDesign::kLatinHypercube;
    read_fields_or_throw(j, path, out.latin_hypercube);
    return;
  }
  if (j == "latin_hypercube")
    archive_fail(path, "a latin hypercube needs its number of samples: {\"latin_hypercube\": n, \"seed\": s}");
  for (const EnumWord<SweepDesign>& w : enum_words(SweepDesign{}))
    if (j == w.word) {
      out.kind = w.value;
      return;
    }
  archive_fail(path, "expected \"grid\", \"zip\" or {\"latin_hypercube\": n, \"seed\": s}, got " + describe_json(j));
}

Json archive_write(const SweepDesignSpec& d) {
  if (d.kind == SweepDesign::kLatinHypercube) return write_fields(d.latin_hypercube);
  return Json(enum_word(d.kind));
}

void archive_read(const Json& j, const std::string& path, FieldPath& out) {
  auto p = parse_field_path(json_string(j, path));
  if (!p) archive_fail(path, p.error().message);
  out = std::move(*p);
}

Json archive_write(const FieldPath& p) { return Json(p.text); }

Status check_sweep(SweepSpec& spec, const std::string& base_dir, const std::string& path) {
  try {
    spec.robot_path = input_file(spec.robot_path, json_key_path(path, "robot"), base_dir);
    check_task(spec.task, json_key_path(path, "task"), base_dir);
    const std::string params = json_key_path(path, "parameters");
    if (spec.parameters.empty()) archive_fail(params, "expected a non-empty list of {\"path\", \"values\" | \"range\"}");
    std::set<std::string> seen;
    for (size_t i = 0; i < spec.parameters.size(); ++i) {
      SweepParameter& p = spec.parameters[i];
      check_parameter(p, json_index_path(params, i), spec.design.kind);
      if (!seen.insert(p.path.text).second)
        archive_fail(json_key_path(json_index_path(params, i), "path"), "'" + p.path.text + "' is swept twice");
    }
    if (spec.design.kind == SweepDesign::kZip) {
      const size_t n = spec.parameters[0].levels().size();
      for (size_t i = 1; i < spec.parameters.size(); ++i)
        if (spec.parameters[i].levels().size() != n)
          archive_fail(json_index_path(params, i), "a zip pairs the lists element by element, so every parameter needs " +
                                                       std::to_string(n) + " values (as parameters[0]), got " +
                                                       std::to_string(spec.parameters[i].levels().size()));
    }
    size_t tasks = 1;
    if (spec.design.kind == SweepDesign::kGrid)
      for (const auto& p : spec.parameters) tasks *= p.levels().size();
    if (tasks > 1000000) archive_fail(params, "the grid has " + std::to_string(tasks) + " tasks (more than a million)");
  } catch (const ArchiveFailure& f) {
    return Error::invalid(f.message);
  }
  return ok_status();
}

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
void set_at(Json& node, const FieldPath& path, size_t s, const Json& value, const std::string& at) {
  const FieldPath::Step& step = path.steps[s];
  const bool last = s + 1 == path.steps.size();
  switch (step.kind) {
    case FieldPath::Step::Kind::kKey: {
      const std::string here = json_key_path(at, step.key);
      if (!node.is_object())
        archive_fail(path.text, "'" + at + "' is " + std::string(node.type_name()) + ", not an object, so it has no key '" +
                                    step.key + "'");
      if (last) {
        // an absent last key is a field left at its default; the robot reader judges it
        node[step.key] = value;
        return;
      }
      if (!node.contains(step.key)) {
        std::string keys;
        for (const auto& item : node.items()) keys += (keys.empty() ? "" : ", ") + item.key();
        archive_fail(path.text, "the robot file has no '" + here + "' (" + (at.empty() ? "the top level" : "'" + at + "'") +
                                    " has: " + (keys.empty() ? "nothing" : keys) + ")");
      }
      set_at(node[step.key], path, s + 1, value, here);
      return;
    }
    case FieldPath::Step::Kind::kIndex:
    case FieldPath::Step::Kind::kEvery: {
      if (!node.is_array()) archive_fail(path.text, "'" + at + "' is " + std::string(node.type_name()) + ", not an array");
      if (step.kind == FieldPath::Step::Kind::kIndex) {
        if (step.index >= node.size())
          archive_fail(path.text, "'" + at + "' has " + std::to_string(node.size()) + " elements, so [" +
                                      std::to_string(step.index) + "] does not exist");
        set_at(node[step.index], path, s + 1, value, json_index_path(at, step.index));
        return;
      }
      if (node.empty()) archive_fail(path.text, "'" + at + "' is empty, so [*] names nothing");
      for (size_t i = 0; i < node.size(); ++i) set_at(node[i], path, s + 1, value, json_index_path(at, i));
      return;
    }
  }
}

}  // namespace

Status set_field(Json& doc, const FieldPath& path, const Json& value, const std::string& where) {
  try {
    set_at(doc, path, 0, value, "");
  } catch (const ArchiveFailure& f) {
    return Error::invalid(where + ": " + f.message);
  }
  return ok_status();
}

// ---------------------------------------------------------------- parameters and designs

std::vector<Json> SweepParameter::levels() const {
  if (!range) return values.value_or(std::vector<Json>{});
  std::vector<Json> out;
  for (int i = 0; i < n; ++i) out.push_back(range_value(*this, n == 1 ? 0.0 : static_cast<double>(i) / (n - 1)));
  return out;
}

Json SweepParameter::sample(double u) const {
  if (range) return range_value(*this, u);
  const std::vector<Json>& v = *values;  // check_sweep: values when there is no range
  return v[std::min(v.size() - 1, static_cast<size_t>(u * static_cast<double>(v.size())))];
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
  Result<Json> j = parse_json_text(text, "the sweep file");
  if (!j) return Error::invalid(source + ": " + j.error().message);
  SweepSpec spec;
  try {
    json_object(*j, "");
    if (j->contains("format") || j->contains("version")) check_file_format(*j, kFormat, kSweepFileVersion, "a sweep file");
    read_fields_or_throw(*j, "", spec, {"format", "version"});
  } catch (const ArchiveFailure& f) {
    return Error::invalid(source + ": " + f.message);
  }
  if (Status st = check_sweep(spec, base_dir); !st) return Error::invalid(source + ": " + st.error().message);
  spec.source_path = source;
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
  std::vector<std::vector<Json>> levels;
  for (const auto& p : spec.parameters) levels.push_back(p.levels());
  switch (spec.design.kind) {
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
      const size_t n = static_cast<size_t>(spec.design.latin_hypercube.samples);
      SplitMix64 rng(static_cast<unsigned long long>(spec.design.latin_hypercube.seed));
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

Result<Json> robot_for_task(const SweepSpec& spec, const Json& base_robot, const SweepPoint& point) {
  Json robot = base_robot;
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

std::string sweep_value_text(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) return format_number(v.get<double>());
  return v.dump();
}

}  // namespace sinew
