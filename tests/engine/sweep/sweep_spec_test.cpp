// Sweep files: field paths, designs (grid, zip, latin hypercube), and the refusal
// of invalid paths and values before anything runs, naming the field.
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "common/atomic_file.hpp"
#include "sweep/sweep_spec.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;

const std::string kRobots = std::string(SINEW_SOURCE_DIR) + "/robots";

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// the issue's example, with the robot path relative to robots/
const char* kExample = R"({"robot": "tripod.json",
  "task": {"kind": "optimize", "gait": "walk", "iterations": 3},
  "design": "grid",
  "parameters": [{"path": "material.youngs_modulus", "values": [20000, 30000, 45000]},
                 {"path": "gaits.walk.target.speed", "range": [0.01, 0.02], "n": 2, "scale": "linear"}]})";

Result<SweepSpec> parse(const std::string& text) { return parse_sweep_json(text, kRobots, "test.sweep.json"); }

SweepJson tripod() {
  auto text = read_file(kRobots + "/tripod.json");
  EXPECT_TRUE(text.ok());
  return SweepJson::parse(*text);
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
  SweepJson robot = tripod();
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
  const SweepJson base = tripod();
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
  const SweepJson base = tripod();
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
      "task.gait: unknown key");

  // a gait the robot does not have
  auto spec = parse(R"({"robot": "tripod.json", "task": {"kind": "optimize", "gait": "gallop"},
    "parameters": [{"path": "ground.friction", "values": [1]}]})");
  ASSERT_TRUE(spec.ok());
  auto r = robot_for_task(*spec, base, expand_sweep(*spec)[0]);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(r.error().message, "no gait named 'gallop' (it has: walk)")) << r.error().message;
}

}  // namespace
}  // namespace sinew
