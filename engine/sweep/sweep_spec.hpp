#pragma once
// Sweep files: many runs of one task over a robot file with some of its fields
// varied. A sweep file is JSON (paths relative to it):
//   {"robot": "../robots/tripod.json",
//    "task": {"kind": "optimize", "gait": "walk", "iterations": 3},
//    "design": "grid",                      // or "zip", or {"latin_hypercube": 32, "seed": 1}
//    "parameters": [{"path": "material.youngs_modulus", "values": [20000, 30000, 45000]},
//                   {"path": "gaits.walk.target.speed", "range": [0.01, 0.02], "n": 2, "scale": "linear"}]}
// A parameter's path is a field of the robot file: keys joined by '.', array
// elements by [i] or every element by [*] (`motors[*].spool_radius`). Everything
// before the last key must exist in the robot file; the last key may be absent (a
// field left at its default, such as `gaits.walk.search_seed`).
//
// The file is read through the field lists below and the JSON archive
// (common/json_archive.hpp); check_sweep adds what relates fields to each other.
// expand_sweep() gives the tasks in a fixed order (the same on every machine and
// every build: the sampler is our own, not the standard library's), and
// robot_for_task() the robot file of one task, read back through the strict robot
// reader, so an unknown field or an out-of-range value is refused naming the field
// and the task before anything runs.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/json_archive.hpp"
#include "common/result.hpp"

namespace sinew {

inline constexpr int kSweepFileVersion = 1;

// a field path: "motors[*].spool_radius" is key motors, every element, key spool_radius
struct FieldPath {
  struct Step {
    enum class Kind { kKey, kIndex, kEvery };
    Kind kind = Kind::kKey;
    std::string key;   // kKey
    size_t index = 0;  // kIndex
    bool operator==(const Step&) const = default;
  };
  std::string text;  // as written
  std::vector<Step> steps;
  bool operator==(const FieldPath&) const = default;
};

Result<FieldPath> parse_field_path(const std::string& text);
// stored as its text, parsed when read
void archive_read(const Json& j, const std::string& path, FieldPath& out);
Json archive_write(const FieldPath& p);

// sets `value` at every place `path` names in `doc`; `where` names the path's origin in messages
Status set_field(Json& doc, const FieldPath& path, const Json& value, const std::string& where);

// one swept field: exactly one of values and range (check_sweep)
struct SweepParameter {
  FieldPath path;
  std::optional<std::vector<Json>> values;    // the levels as listed (numbers, strings, booleans)
  std::optional<std::array<double, 2>> range;  // [lo, hi]: n points (grid, zip) or sampled (latin hypercube)
  int n = 0;
  bool log_scale = false;  // "scale": "log" (lo and hi > 0) or "linear"
  bool integer = false;    // rounds every value to the nearest integer
  // the levels of a grid or zip: the values, or the range's n points (both ends included)
  std::vector<Json> levels() const;
  // the value at u in [0, 1) for a latin hypercube
  Json sample(double u) const;
  bool operator==(const SweepParameter&) const = default;
};

enum class SweepDesign { kGrid, kZip, kLatinHypercube };

struct LatinHypercube {
  int samples = 0;
  int seed = 1;
  bool operator==(const LatinHypercube&) const = default;
};

// "design": a word ("grid", "zip") or an object ({"latin_hypercube": n, "seed": s}), so it archives itself
struct SweepDesignSpec {
  SweepDesign kind = SweepDesign::kGrid;
  LatinHypercube latin_hypercube;  // kLatinHypercube
  bool operator==(const SweepDesignSpec&) const = default;
};
void archive_read(const Json& j, const std::string& path, SweepDesignSpec& out);
Json archive_write(const SweepDesignSpec& d);

enum class SweepTaskKind { kOptimize, kSimulate, kCalibrate };

// what every task runs (a task is one sinew --headless optimize, simulate or calibrate)
struct SweepTaskSpec {
  SweepTaskKind kind = SweepTaskKind::kOptimize;
  // optimize
  std::string gait;
  std::optional<int> iterations;             // the gait's own cap when absent (calibrate: its cap too)
  std::string method = "gauss-newton";       // or "lbfgs"
  std::string warm_start;                    // a result file (absolute path once checked), optional
  // simulate
  std::string controls;                      // a controls file (absolute path), optional: zero controls
  std::optional<int> steps;
  bool settle = true;
  // calibrate (also `controls`, the controls that were played, required; `iterations` its cap)
  std::string tracking;                      // a tracking file (absolute path)
  std::string fit;                           // parameters, comma separated ("youngs_modulus,friction")
  bool align_rigid = false;
  double time_offset = 0;
  bool operator==(const SweepTaskSpec&) const = default;
};

struct SweepSpec {
  std::string source_path;  // the sweep file, as given
  std::string robot_path;   // absolute once checked
  SweepTaskSpec task;
  SweepDesignSpec design;
  std::vector<SweepParameter> parameters;
  bool operator==(const SweepSpec&) const = default;
};

// one task: the value of each parameter (same order as SweepSpec::parameters)
struct SweepPoint {
  int index = 0;
  std::vector<Json> values;
  bool operator==(const SweepPoint&) const = default;
};

// ---------------------------------------------------------------- the sweep file's fields

inline std::span<const EnumWord<SweepDesign>> enum_words(SweepDesign) {
  static constexpr EnumWord<SweepDesign> w[] = {
      {SweepDesign::kGrid, "grid"}, {SweepDesign::kZip, "zip"}, {SweepDesign::kLatinHypercube, "latin_hypercube"}};
  return w;
}
inline std::span<const EnumWord<SweepTaskKind>> enum_words(SweepTaskKind) {
  static constexpr EnumWord<SweepTaskKind> w[] = {
      {SweepTaskKind::kOptimize, "optimize"}, {SweepTaskKind::kSimulate, "simulate"}, {SweepTaskKind::kCalibrate, "calibrate"}};
  return w;
}

template <class V, FieldsOf<LatinHypercube> T>
void visit_fields(V& v, T& d) {
  v(Field("latin_hypercube").about("the number of samples").required().within(1, 100000), d.samples);
  v(Field("seed").about("the same seed gives the same tasks on every machine").within(0, 2147483647), d.seed);
}

template <class V, FieldsOf<SweepParameter> T>
void visit_fields(V& v, T& p) {
  // (only_if reads range as each line runs: the reader has read it by then)
  constexpr const char* kRangeOnly = "only applies to a \"range\"";
  v(Field("path").about("a robot-file field, e.g. \"material.youngs_modulus\"").required(), p.path);
  v(Field("values").about("the levels: numbers, strings or true/false"), p.values);
  v(Field("range").shaped("[lo, hi]"), p.range);
  v(Field("n").about("the number of points of a range").within(1, 100000).omit_default().only_if(p.range.has_value(), kRangeOnly), p.n);
  v(Field("scale").words("log", "linear").only_if(p.range.has_value(), kRangeOnly), p.log_scale);
  v(Field("integer").about("round every value to the nearest integer").omit_default(), p.integer);
}

template <class V, FieldsOf<SweepTaskSpec> T>
void visit_fields(V& v, T& t) {
  // (only_if reads kind as each line runs: the reader has read it by then)
  using K = SweepTaskKind;
  const auto is = [&t](K k) { return t.kind == k; };
  constexpr const char* kOptimize = "applies to \"kind\": \"optimize\" only";
  constexpr const char* kSimulate = "applies to \"kind\": \"simulate\" only";
  constexpr const char* kCalibrate = "applies to \"kind\": \"calibrate\" only";
  v(Field("kind").required(), t.kind);
  v(Field("gait").about("the gait to optimize, by its name in the robot file").nonempty().only_if(is(K::kOptimize), kOptimize), t.gait);
  v(Field("iterations").ge(is(K::kCalibrate) ? 1 : 0).le(is(K::kCalibrate) ? 1000 : 10000)
        .only_if(is(K::kOptimize) || is(K::kCalibrate), "applies to \"kind\": \"optimize\" or \"calibrate\" only"), t.iterations);
  v(Field("method").about("\"gauss-newton\" or \"lbfgs\"").only_if(is(K::kOptimize), kOptimize), t.method);
  v(Field("warm_start").about("a result file to start from").nonempty().omit_default().only_if(is(K::kOptimize), kOptimize), t.warm_start);
  v(Field("controls").about("a controls or result file; simulate: none is zero controls").nonempty().omit_default()
        .only_if(is(K::kSimulate) || is(K::kCalibrate), "applies to \"kind\": \"simulate\" or \"calibrate\" only"), t.controls);
  v(Field("steps").within(1, 100000000).only_if(is(K::kSimulate), kSimulate), t.steps);
  v(Field("settle").about("settle under gravity first").only_if(is(K::kSimulate), kSimulate), t.settle);
  v(Field("tracking").about("the tracking file the fit follows").nonempty().only_if(is(K::kCalibrate), kCalibrate), t.tracking);
  v(Field("fit").about("the parameters to fit, e.g. \"youngs_modulus,friction\"").nonempty().only_if(is(K::kCalibrate), kCalibrate), t.fit);
  v(Field("align").words("rigid", "none").only_if(is(K::kCalibrate), kCalibrate), t.align_rigid);
  v(Field("time_offset").in("s").only_if(is(K::kCalibrate), kCalibrate), t.time_offset);
}

// source_path is where the file was read from, not a field
template <class V, FieldsOf<SweepSpec> T>
void visit_fields(V& v, T& s) {
  v(Field("robot").about("the base robot file, relative to the sweep file").required().nonempty(), s.robot_path);
  v(Field("task").required(), s.task);
  v(Field("design"), s.design);
  v(Field("parameters").about("the swept fields, at least one").required(), s.parameters);
}

template <class V, FieldsOf<SweepPoint> T>
void visit_fields(V& v, T& p) {
  v(Field("index").required().ge(0), p.index);
  v(Field("values").required(), p.values);
}

// What the field lists cannot say, each naming its field under `path`: values xor range, a
// kind's required keys, what the design needs of a range; integer values rounded; input files
// made absolute against `base_dir` (they must exist).
Status check_sweep(SweepSpec& spec, const std::string& base_dir, const std::string& path = "");

// reads and checks a sweep file; `base_dir` resolves its relative paths (the sweep file's folder)
Result<SweepSpec> parse_sweep_json(const std::string& text, const std::string& base_dir, const std::string& source);
Result<SweepSpec> load_sweep(const std::string& path);

// the tasks, index 0.. in a fixed order: grid with the last parameter varying fastest,
// zip element by element, latin hypercube sample by sample
std::vector<SweepPoint> expand_sweep(const SweepSpec& spec);

// the robot file of one task: the base robot's JSON with the point's values set,
// checked by the robot reader (an error names the task, the parameter and the field)
Result<Json> robot_for_task(const SweepSpec& spec, const Json& base_robot, const SweepPoint& point);

// a value as a table cell and a file name part: numbers with up to 10 significant digits
std::string sweep_value_text(const Json& v);

// deterministic 64-bit generator (splitmix64) for the latin hypercube: the same
// numbers on every platform and standard library
class SplitMix64 {
 public:
  explicit SplitMix64(unsigned long long seed) : state_(seed) {}
  unsigned long long next();
  double uniform();                  // [0, 1) with 53 random bits
  size_t below(size_t n);            // [0, n), unbiased
 private:
  unsigned long long state_;
};

}  // namespace sinew
