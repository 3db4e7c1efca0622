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
// expand_sweep() gives the tasks in a fixed order (the same on every machine and
// every build: the sampler is our own, not the standard library's), and
// robot_for_task() the robot file of one task, read back through the strict robot
// reader, so an unknown field or an out-of-range value is refused naming the field
// and the task before anything runs.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/result.hpp"

namespace sinew {

using SweepJson = nlohmann::ordered_json;

// a field path: "motors[*].spool_radius" is key motors, every element, key spool_radius
struct FieldPath {
  struct Step {
    enum class Kind { kKey, kIndex, kEvery };
    Kind kind = Kind::kKey;
    std::string key;   // kKey
    size_t index = 0;  // kIndex
  };
  std::string text;  // as written
  std::vector<Step> steps;
};

Result<FieldPath> parse_field_path(const std::string& text);

// sets `value` at every place `path` names in `doc`; `where` names the path's origin in messages
Status set_field(SweepJson& doc, const FieldPath& path, const SweepJson& value, const std::string& where);

// one swept field
struct SweepParameter {
  FieldPath path;
  std::vector<SweepJson> values;  // "values": the levels as listed (numbers, strings, booleans)
  // "range": [lo, hi] with "n" points (grid, zip) or sampled (latin hypercube)
  bool has_range = false;
  double lo = 0, hi = 0;
  int n = 0;
  bool log_scale = false;  // "scale": "log" (lo and hi > 0) or "linear"
  bool integer = false;    // "integer": true rounds every value to the nearest integer
  // the levels of a grid or zip: the values, or the range's n points (both ends included)
  std::vector<SweepJson> levels() const;
  // the value at u in [0, 1) for a latin hypercube
  SweepJson sample(double u) const;
};

enum class SweepDesign { kGrid, kZip, kLatinHypercube };

enum class SweepTaskKind { kOptimize, kSimulate, kCalibrate };

// what every task runs (a task is one sinew --headless optimize or simulate)
struct SweepTaskSpec {
  SweepTaskKind kind = SweepTaskKind::kOptimize;
  // optimize
  std::string gait;
  std::optional<int> iterations;             // the gait's own cap when absent
  std::string method = "gauss-newton";       // or "lbfgs"
  std::string warm_start;                    // a result file (absolute path once parsed), optional
  // simulate
  std::string controls;                      // a controls file (absolute path), optional: zero controls
  std::optional<int> steps;
  bool settle = true;
  // calibrate (also `controls`, the controls that were played, required; `iterations` its cap)
  std::string tracking;                      // a tracking file (absolute path)
  std::string fit;                           // parameters, comma separated ("youngs_modulus,friction")
  bool align_rigid = false;
  double time_offset = 0;
};

struct SweepSpec {
  std::string source_path;  // the sweep file, as given
  std::string robot_path;   // absolute
  SweepTaskSpec task;
  SweepDesign design = SweepDesign::kGrid;
  int samples = 0;          // latin hypercube
  unsigned long long seed = 1;
  std::vector<SweepParameter> parameters;
  SweepJson text_json;      // the sweep file as read (for the folder's record)
};

// one task: the value of each parameter (same order as SweepSpec::parameters)
struct SweepPoint {
  int index = 0;
  std::vector<SweepJson> values;
};

// reads and checks a sweep file; `base_dir` resolves its relative paths (the sweep file's folder)
Result<SweepSpec> parse_sweep_json(const std::string& text, const std::string& base_dir, const std::string& source);
Result<SweepSpec> load_sweep(const std::string& path);

// the tasks, index 0.. in a fixed order: grid with the last parameter varying fastest,
// zip element by element, latin hypercube sample by sample
std::vector<SweepPoint> expand_sweep(const SweepSpec& spec);

// the robot file of one task: the base robot's JSON with the point's values set,
// checked by the robot reader (an error names the task, the parameter and the field)
Result<SweepJson> robot_for_task(const SweepSpec& spec, const SweepJson& base_robot, const SweepPoint& point);

// a value as a table cell and a file name part: numbers with up to 10 significant digits
std::string sweep_value_text(const SweepJson& v);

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
