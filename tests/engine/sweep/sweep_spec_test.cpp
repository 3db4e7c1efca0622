// Sweep files: field paths, designs (grid, zip, latin hypercube), the field lists (every
// field round-trips; unknown keys and wrong types are refused by path), and the refusal
// of invalid paths and values before anything runs, naming the field.
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "../field_test_util.hpp"
#include "common/atomic_file.hpp"
#include "sweep/sweep_spec.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;
using testing::expect_round_trip;

const std::string kRobots = std::string(SINEW_SOURCE_DIR) + "/robots";

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// the issue's example, with the robot path relative to robots/
const char* kExample = R"({"robot": "tripod.json",
  "task": {"kind": "optimize", "gait": "walk", "iterations": 3},
  "design": "grid",
  "parameters": [{"path": "material.youngs_modulus", "values": [20000, 30000, 45000]},
                 {"path": "gaits.walk.target.speed", "range": [0.01, 0.02], "n": 2, "scale": "linear"}]})";

Result<SweepSpec> parse(const std::string& text) { return parse_sweep_json(text, kRobots, "test.sweep.json"); }

Json tripod() {
  auto text = read_file(kRobots + "/tripod.json");
  EXPECT_TRUE(text.ok());
  return Json::parse(*text);
}

TEST(FieldPath, ParsesKeysIndicesAndEvery) {
  auto p = parse_field_path("motors[*].spool_radius");
  ASSERT_TRUE(p.ok()) << p.error().message;
  ASSERT_EQ(p->steps.size(), 3u);
  EXPECT_EQ(p->steps[0].key, "motors");
  EXPECT_EQ(p->steps[1].kind, FieldPath::Step::Kind::kEvery);
  EXPECT_EQ(p->steps[2].key, "spool_radius");
  auto q = parse_field_path("cables[1].points[0].triangle");
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(q->steps[1].kind, FieldPath::Step::Kind::kIndex);
  EXPECT_EQ(q->steps[1].index, 1u);
  for (const char* bad : {"", "a..b", "a.", ".a", "a[", "a[x]", "a[-1]", "motors[*]", "a b"}) {
    auto r = parse_field_path(bad);
    EXPECT_FALSE(r.ok()) << bad;
    if (!r.ok()) {
      EXPECT_TRUE(contains(r.error().message, "not a field path")) << r.error().message;
    }
  }
}

TEST(FieldPath, SetsEveryElementAndRefusesWhatIsNotThere) {
  Json robot = tripod();
  ASSERT_TRUE(set_field(robot, *parse_field_path("motors[*].spool_radius"), 0.007, "t").ok());
  for (const auto& m : robot["motors"]) EXPECT_EQ(m["spool_radius"], 0.007);
  // the last key may be absent: a field left at its default
  ASSERT_TRUE(set_field(robot, *parse_field_path("gaits.walk.search_seed"), 5, "t").ok());
  EXPECT_EQ(robot["gaits"]["walk"]["search_seed"], 5);
  // everything before it must exist
  auto st = set_field(robot, *parse_field_path("gaits.run.iterations"), 3, "where");
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.error().message, "where: gaits.run.iterations: the robot file has no 'gaits.run'")) << st.error().message;
  EXPECT_TRUE(contains(st.error().message, "walk")) << st.error().message;  // what there is instead
  st = set_field(robot, *parse_field_path("motors[5].spool_radius"), 0.01, "t");
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.error().message, "'motors' has 2 elements")) << st.error().message;
  st = set_field(robot, *parse_field_path("material[0].density"), 1, "t");
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.error().message, "not an array")) << st.error().message;
}

TEST(SweepSpec, TheIssuesExampleIsSixTasksLastParameterFastest) {
  auto spec = parse(kExample);
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  EXPECT_EQ(spec->robot_path, fs::weakly_canonical(kRobots + "/tripod.json").string());
  EXPECT_EQ(spec->task.gait, "walk");
  EXPECT_EQ(*spec->task.iterations, 3);
  const auto points = expand_sweep(*spec);
  ASSERT_EQ(points.size(), 6u);
  const double e[] = {20000, 30000, 45000};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(points[i].index, i);
    EXPECT_EQ(points[i].values[0].get<double>(), e[i / 2]);
    EXPECT_DOUBLE_EQ(points[i].values[1].get<double>(), i % 2 == 0 ? 0.01 : 0.02);
  }
  // every task's robot file is valid and carries its values
  const Json base = tripod();
  for (const auto& pt : points) {
    auto robot = robot_for_task(*spec, base, pt);
    ASSERT_TRUE(robot.ok()) << robot.error().message;
    EXPECT_EQ((*robot)["material"]["youngs_modulus"], pt.values[0]);
    EXPECT_EQ((*robot)["gaits"]["walk"]["target"]["speed"], pt.values[1]);
  }
}

TEST(SweepSpec, LogRangesZipAndIntegers) {
  auto spec = parse(R"({"robot": "tripod.json", "task": {"kind": "simulate", "steps": 4}, "design": "zip",
    "parameters": [{"path": "ground.friction", "range": [100, 10000], "n": 3, "scale": "log"},
                   {"path": "gaits.walk.search_seed", "values": [1, 2, 3]}]})");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  const auto points = expand_sweep(*spec);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_DOUBLE_EQ(points[0].values[0].get<double>(), 100);
  EXPECT_NEAR(points[1].values[0].get<double>(), 1000, 1e-9);
  EXPECT_DOUBLE_EQ(points[2].values[0].get<double>(), 10000);
  EXPECT_EQ(points[2].values[1], 3);
  // a zip needs lists of one length
  auto bad = parse(R"({"robot": "tripod.json", "task": {"kind": "simulate"}, "design": "zip",
    "parameters": [{"path": "ground.friction", "values": [1, 2]}, {"path": "material.density", "values": [1, 2, 3]}]})");
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(contains(bad.error().message, "parameters[1]: a zip pairs the lists")) << bad.error().message;
}

TEST(SweepSpec, LatinHypercubeHasOneSampleInEveryStratumAndIsReproducible) {
  const std::string text = R"({"robot": "tripod.json", "task": {"kind": "optimize", "gait": "walk"},
    "design": {"latin_hypercube": 16, "seed": 7},
    "parameters": [{"path": "material.youngs_modulus", "range": [20000, 40000]},
                   {"path": "ground.friction", "range": [100, 10000], "scale": "log"},
                   {"path": "gaits.walk.search_seed", "range": [1, 1000], "integer": true}]})";
  auto spec = parse(text);
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  const auto points = expand_sweep(*spec);
  ASSERT_EQ(points.size(), 16u);
  std::set<int> strata_e, strata_mu;
  for (const auto& pt : points) {
    const double e = pt.values[0].get<double>(), mu = pt.values[1].get<double>();
    ASSERT_GE(e, 20000);
    ASSERT_LT(e, 40000);
    strata_e.insert(static_cast<int>((e - 20000) / 20000 * 16));
    strata_mu.insert(static_cast<int>(std::log(mu / 100) / std::log(100.0) * 16));
    EXPECT_TRUE(pt.values[2].is_number_integer());
  }
  EXPECT_EQ(strata_e.size(), 16u);
  EXPECT_EQ(strata_mu.size(), 16u);
  // the same sweep file gives the same tasks (on every machine: our own generator)
  const auto again = expand_sweep(*parse(text));
  for (size_t i = 0; i < points.size(); ++i) EXPECT_EQ(points[i].values, again[i].values);
  // splitmix64's published first output for seed 0
  SplitMix64 rng(0);
  EXPECT_EQ(rng.next(), 0xe220a8397b1dcdafULL);
  // another seed, other samples
  std::string other = text;
  other.replace(other.find("\"seed\": 7"), 9, "\"seed\": 8");
  EXPECT_NE(expand_sweep(*parse(other))[0].values, points[0].values);
}

TEST(SweepSpec, InvalidPathsAndValuesAreRefusedNamingTheField) {
  const Json base = tripod();
  // judged by the robot reader, for the first task that breaks it
  const auto refused = [&](const std::string& parameter, const std::vector<std::string>& parts) {
    auto spec = parse(R"({"robot": "tripod.json", "task": {"kind": "optimize", "gait": "walk"},
      "parameters": [)" + parameter + "]}");
    ASSERT_TRUE(spec.ok()) << spec.error().message;
    std::string message;
    for (const auto& pt : expand_sweep(*spec))
      if (auto r = robot_for_task(*spec, base, pt); !r) {
        message = r.error().message;
        break;
      }
    ASSERT_FALSE(message.empty()) << parameter << " was accepted";
    for (const auto& part : parts) EXPECT_TRUE(contains(message, part)) << message;
  };
  refused(R"({"path": "material.youngs_modulu", "values": [1e4]})", {"material.youngs_modulu", "unknown key"});
  refused(R"({"path": "material.poisson_ratio", "values": [0.3, 0.6]})", {"task 1", "material.poisson_ratio"});
  refused(R"({"path": "motors[*].spool_radius", "values": ["big"]})", {"motors[0].spool_radius", "expected a number"});
  refused(R"({"path": "gaits.walk.iterations", "values": [2.5]})", {"gaits.walk.iterations", "integer"});
  refused(R"({"path": "gaits.walk.target.speed", "values": [-1]})", {"gaits.walk.target.speed"});
  refused(R"({"path": "ground.frictoin", "values": [1]})", {"ground.frictoin", "unknown key"});
  refused(R"({"path": "gait.walk.iterations", "values": [1]})", {"gait.walk.iterations", "no 'gait'"});

  // the sweep file itself
  const auto bad = [&](const std::string& text, const std::string& part) {
    auto r = parse(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_TRUE(contains(r.error().message, part)) << r.error().message;
  };
  const std::string head = R"({"robot": "tripod.json", "task": {"kind": "optimize", "gait": "walk"}, )";
  bad(head + R"("parameters": [{"path": "ground.friction", "range": [1, 2]}]})", "parameters[0].n: missing");
  bad(head + R"("parameters": [{"path": "ground.friction", "range": [2, 1], "n": 2}]})", "lo < hi");
  bad(head + R"("parameters": [{"path": "ground.friction", "range": [0, 1], "n": 2, "scale": "log"}]})", "lo > 0");
  bad(head + R"("parameters": [{"path": "ground.friction", "values": []}]})", "non-empty list");
  bad(head + R"("parameters": [{"path": "ground..friction", "values": [1]}]})", "parameters[0].path");
  bad(head + R"("parameters": [{"path": "ground.friction", "values": [1], "step": 2}]})", "parameters[0].step: unknown key");
  bad(head + R"("design": "random", "parameters": [{"path": "ground.friction", "values": [1]}]})", "design");
  bad(R"({"robot": "nope.json", "task": {"kind": "simulate"}, "parameters": [{"path": "a", "values": [1]}]})",
      "robot: 'nope.json' not found");
  bad(R"({"robot": "tripod.json", "task": {"kind": "calibrate"}, "parameters": [{"path": "a", "values": [1]}]})",
      "task.tracking: missing");
  bad(R"({"robot": "tripod.json", "task": {"kind": "optimize"}, "parameters": [{"path": "a", "values": [1]}]})",
      "task.gait: missing");
  bad(R"({"robot": "tripod.json", "task": {"kind": "simulate", "gait": "walk"}, "parameters": [{"path": "a", "values": [1]}]})",
      "task.gait: applies to \"kind\": \"optimize\" only");

  // a gait the robot does not have
  auto spec = parse(R"({"robot": "tripod.json", "task": {"kind": "optimize", "gait": "gallop"},
    "parameters": [{"path": "ground.friction", "values": [1]}]})");
  ASSERT_TRUE(spec.ok());
  auto r = robot_for_task(*spec, base, expand_sweep(*spec)[0]);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(r.error().message, "no gait named 'gallop' (it has: walk)")) << r.error().message;
}

// members a struct holds but does not store, each for a reason
TEST(SweepFields, EveryMemberIsListedOrNamedAsNotStored) {
  EXPECT_EQ(member_count<SweepTaskSpec>(), field_count<SweepTaskSpec>());
  EXPECT_EQ(member_count<SweepParameter>(), field_count<SweepParameter>());
  EXPECT_EQ(member_count<LatinHypercube>(), field_count<LatinHypercube>());
  EXPECT_EQ(member_count<SweepPoint>(), field_count<SweepPoint>());
  // source_path is where the file was read from
  EXPECT_EQ(member_count<SweepSpec>(), field_count<SweepSpec>() + 1);
}

TEST(SweepFields, EveryFieldRoundTrips) {
  // each kind of task has fields of its own
  SweepTaskSpec optimize;
  optimize.gait = "walk";
  optimize.iterations = 7;
  optimize.method = "lbfgs";
  optimize.warm_start = "prior.json";
  expect_round_trip(optimize, {"kind"});  // optimize is the default kind
  SweepTaskSpec simulate;
  simulate.kind = SweepTaskKind::kSimulate;
  simulate.controls = "controls.json";
  simulate.steps = 9;
  simulate.settle = false;
  expect_round_trip(simulate);
  SweepTaskSpec calibrate;
  calibrate.kind = SweepTaskKind::kCalibrate;
  calibrate.iterations = 3;
  calibrate.controls = "played.csv";
  calibrate.tracking = "track.csv";
  calibrate.fit = "youngs_modulus,friction";
  calibrate.align_rigid = true;
  calibrate.time_offset = 0.25;
  expect_round_trip(calibrate);

  // a parameter has values or a range
  SweepParameter listed;
  listed.path = *parse_field_path("motors[*].spool_radius");
  listed.values = std::vector<Json>{Json(1), Json("x"), Json(true)};
  listed.integer = true;
  expect_round_trip(listed, {"range"});
  SweepParameter ranged;
  ranged.path = *parse_field_path("ground.friction");
  ranged.range = std::array<double, 2>{100, 10000};
  ranged.n = 3;
  ranged.log_scale = true;
  ranged.integer = true;
  expect_round_trip(ranged, {"values"});

  LatinHypercube lhs;
  lhs.samples = 32;
  lhs.seed = 5;
  expect_round_trip(lhs);
  SweepPoint point;
  point.index = 3;
  point.values = {Json(1.5), Json("x")};
  expect_round_trip(point);

  SweepSpec spec;
  spec.robot_path = "robots/tripod.json";
  spec.task = simulate;
  spec.design.kind = SweepDesign::kLatinHypercube;
  spec.design.latin_hypercube = lhs;
  ranged.n = 0;  // a latin hypercube samples its ranges
  spec.parameters = {ranged, listed};
  expect_round_trip(spec);
}

TEST(SweepFields, TheDesignIsAWordOrAnObject) {
  const auto read = [](const char* text) {
    SweepDesignSpec d;
    try {
      archive_read(Json::parse(text), "design", d);
    } catch (const ArchiveFailure& f) {
      return f.message;
    }
    return std::string(enum_word(d.kind)) + " " + std::to_string(d.latin_hypercube.samples) + " " +
           std::to_string(d.latin_hypercube.seed);
  };
  EXPECT_EQ(read(R"("grid")"), "grid 0 1");
  EXPECT_EQ(read(R"("zip")"), "zip 0 1");
  EXPECT_EQ(read(R"({"latin_hypercube": 8})"), "latin_hypercube 8 1");
  EXPECT_EQ(read(R"({"latin_hypercube": 8, "seed": 3})"), "latin_hypercube 8 3");
  EXPECT_EQ(read(R"("latin_hypercube")"),
            "design: a latin hypercube needs its number of samples: {\"latin_hypercube\": n, \"seed\": s}");
  EXPECT_EQ(read("3"), "design: expected \"grid\", \"zip\" or {\"latin_hypercube\": n, \"seed\": s}, got number 3");
  EXPECT_EQ(read(R"({"seed": 3})"), "design.latin_hypercube: missing");
  EXPECT_EQ(read(R"({"latin_hypercube": 0})"), "design.latin_hypercube: must be in [1, 100000], got 0");
  for (const SweepDesign d : {SweepDesign::kGrid, SweepDesign::kZip}) {
    SweepDesignSpec back;
    archive_read(archive_write(SweepDesignSpec{d, {}}), "design", back);
    EXPECT_EQ(back.kind, d);
  }
}

// a parsed sweep written through its field lists reads back the same (its paths made absolute)
TEST(SweepFields, AParsedSweepWrittenAndReadAgainIsTheSame) {
  for (const std::string& text : {std::string(kExample), std::string(R"({"robot": "tripod.json",
      "task": {"kind": "simulate", "steps": 4, "settle": false}, "design": {"latin_hypercube": 4, "seed": 9},
      "parameters": [{"path": "ground.friction", "range": [100, 10000], "scale": "log", "integer": true},
                     {"path": "gaits.walk.search_seed", "values": [1.4, 2.6], "integer": true}]})")}) {
    auto spec = parse(text);
    ASSERT_TRUE(spec.ok()) << spec.error().message;
    auto again = parse(write_fields(*spec).dump());
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_TRUE(*again == *spec) << write_fields(*spec).dump();
    EXPECT_EQ(expand_sweep(*again), expand_sweep(*spec));
  }
}

TEST(SweepFields, UnknownKeysAndWrongTypesAreRefusedByPath) {
  const auto refused = [](const std::string& text, const std::string& message) {
    auto r = parse(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_EQ(r.error().message, "test.sweep.json: " + message);
  };
  const std::string params = R"("parameters": [{"path": "ground.friction", "values": [1]}])";
  refused(R"({"robot": "tripod.json", "task": {"kind": "optimize", "gait": "walk", "iteration": 3}, )" + params + "}",
          "task.iteration: unknown key (expected one of: kind, gait, iterations, method, warm_start, controls, steps, "
          "settle, tracking, fit, align, time_offset)");
  refused(R"({"robot": "tripod.json", "task": {"kind": "simulate"}, "desing": "zip", )" + params + "}",
          "desing: unknown key (expected one of: format, version, robot, task, design, parameters)");
  refused(R"({"robot": "tripod.json", "task": {"kind": "simulate"}, "design": {"latin_hypercube": 4, "sed": 1}, )" +
              params + "}",
          "design.sed: unknown key (expected one of: latin_hypercube, seed)");
  refused(R"({"robot": "tripod.json", "task": {"kind": "simulate", "steps": "many"}, )" + params + "}",
          "task.steps: expected an integer, got string");
  refused(R"({"robot": "tripod.json", "task": {"kind": "walk"}, )" + params + "}",
          "task.kind: expected \"optimize\", \"simulate\" or \"calibrate\", got string \"walk\"");
  refused(R"({"robot": 3, "task": {"kind": "simulate"}, )" + params + "}", "robot: expected a string, got number");
  const std::string head = R"({"robot": "tripod.json", "task": {"kind": "simulate"}, "parameters": )";
  refused(head + R"([{"path": 3, "values": [1]}]})", "parameters[0].path: expected a string, got number");
  refused(head + R"([{"path": "ground.friction", "values": 1}]})", "parameters[0].values: expected an array, got number");
  refused(head + R"([{"path": "ground.friction", "values": [1, {"a": 1}]}]})",
          "parameters[0].values[1]: expected a number, a string or true/false, got object");
  refused(head + R"([{"path": "ground.friction", "range": [1, 2, 3], "n": 2}]})",
          "parameters[0].range: expected [lo, hi], got 3 numbers");
  refused(head + R"([{"path": "ground.friction", "range": [1, 2], "n": 2, "scale": "cubic"}]})",
          "parameters[0].scale: expected \"log\" or \"linear\", got string \"cubic\"");
  refused(head + R"([{"path": "ground.friction", "values": [1], "integer": "yes"}]})",
          "parameters[0].integer: expected true or false, got string");
  refused(head + R"([{"path": "ground.friction", "values": [1], "n": 2}]})", "parameters[0].n: only applies to a \"range\"");
  refused(head + R"([{"path": "ground.friction", "values": [1], "range": [1, 2]}]})",
          "parameters[0]: give exactly one of \"values\" (a list) or \"range\" ([lo, hi] with \"n\")");
  refused(head + R"({}})", "parameters: expected an array, got object");
  refused(R"({"format": "sinew-robot", "robot": "tripod.json", "task": {"kind": "simulate"}, )" + params + "}",
          "format: not a sweep file (expected \"format\": \"sinew-sweep\", got string \"sinew-robot\")");
  refused(R"({"robot": "tripod.json", "task": {"kind": "optimize", "gait": "walk", "method": "newton"}, )" + params + "}",
          "task.method: expected \"gauss-newton\" or \"lbfgs\", got \"newton\"");
}

}  // namespace
}  // namespace sinew
