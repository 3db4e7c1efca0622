// Trajectory files: the documented layout, exact round trips, non-finite values, damaged
// files refused by path, and the fields through the archive.
#include "io/trajectory_io.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../test_robots.hpp"
#include "common/atomic_file.hpp"
#include "common/json_archive.hpp"
#include "io_test_support.hpp"

namespace sinew {
namespace {

using io_test::contains;
using io_test::error_of;
using io_test::line_column_at;
using io_test::simulate_box;
using io_test::Simulated;
using io_test::TempDir;

// ---------------------------------------------------------------- files

TEST(TrajectoryFile, RoundTripsExactly) {
  const Simulated s = simulate_box(4);
  ASSERT_TRUE(s.model);
  ASSERT_TRUE(s.trajectory.ok()) << testing::describe(s.trajectory);
  const TrajectoryRecord r = make_trajectory_record(*s.model, s.trajectory, "robots/box.json");
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.steps(), 4);
  EXPECT_EQ(r.requested_steps, 4);
  EXPECT_EQ(r.nodes, s.model->num_nodes());
  ASSERT_EQ(r.com.size(), 5u);
  EXPECT_LT((r.com[2] - center_of_mass(*s.model, s.trajectory.states[2])).norm(), 1e-15);

  TempDir dir;
  const std::string path = dir.file("traj.json");
  ASSERT_TRUE(save_trajectory(path, r).ok());

  // the documented layout
  auto text = read_file(path);
  ASSERT_TRUE(text.ok());
  const nlohmann::json j = nlohmann::json::parse(*text);  // any JSON reader reads it
  EXPECT_EQ(j["format"], "sinew-trajectory");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["robot"], "robots/box.json");
  EXPECT_EQ(j["robot_name"], "box");
  EXPECT_EQ(j["steps"], 4);
  EXPECT_EQ(j["nodes"], s.model->num_nodes());
  EXPECT_EQ(j["complete"], true);
  EXPECT_EQ(j["states"].size(), 5u);
  EXPECT_EQ(j["states"][0].size(), static_cast<size_t>(3 * s.model->num_nodes()));
  EXPECT_EQ(j["com"][0].size(), 3u);
  EXPECT_EQ(j["reports"].size(), 4u);
  EXPECT_EQ(j["reports"][0]["status"], "converged");

  auto back = load_trajectory(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->robot, r.robot);
  EXPECT_EQ(back->robot_name, r.robot_name);
  EXPECT_EQ(back->dt, r.dt);
  EXPECT_EQ(back->nodes, r.nodes);
  EXPECT_TRUE(back->complete);
  ASSERT_EQ(back->states.size(), r.states.size());
  for (size_t k = 0; k < r.states.size(); ++k) {
    EXPECT_EQ(back->states[k], r.states[k]) << "state " << k;  // shortest round-trip numbers: exact
    EXPECT_EQ(back->com[k], r.com[k]);
  }
  for (size_t k = 0; k < r.reports.size(); ++k) {
    EXPECT_EQ(back->reports[k].status, r.reports[k].status);
    EXPECT_EQ(back->reports[k].iterations, r.reports[k].iterations);
    EXPECT_EQ(back->reports[k].residual, r.reports[k].residual);
    EXPECT_EQ(back->reports[k].seconds, r.reports[k].seconds);
  }
}

TEST(TrajectoryFile, IncompleteRunsAndNonFiniteValuesAreKept) {
  TrajectoryRecord r;
  r.robot = "r.json";
  r.robot_name = "r";
  r.dt = 0.01;
  r.nodes = 1;
  r.complete = false;
  r.requested_steps = 10;
  r.states = {Eigen::Vector3d(0, 1, 2), Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 1, 2)};
  r.com = {Eigen::Vector3d(0, 1, 2), Eigen::Vector3d(std::numeric_limits<double>::infinity(), 1, 2)};
  StepReport failed;
  failed.status = StepStatus::kNonFinite;
  failed.iterations = 3;
  failed.residual = std::numeric_limits<double>::infinity();
  r.reports = {failed};
  auto back = parse_trajectory_json(trajectory_to_json(r));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_FALSE(back->complete);
  EXPECT_EQ(back->requested_steps, 10);
  EXPECT_EQ(back->steps(), 1);
  EXPECT_TRUE(std::isnan(back->states[1][0]));  // written as null
  EXPECT_EQ(back->states[1][1], 1.0);
  EXPECT_EQ(back->reports[0].status, StepStatus::kNonFinite);
  EXPECT_TRUE(std::isnan(back->reports[0].residual));
}

TEST(TrajectoryFile, DamagedFilesAreRejected) {
  const Simulated s = simulate_box(2);
  ASSERT_TRUE(s.model);
  const std::string good = trajectory_to_json(make_trajectory_record(*s.model, s.trajectory, "box.json"));
  ASSERT_TRUE(parse_trajectory_json(good).ok());
  const auto edit = [&](const std::function<void(nlohmann::ordered_json&)>& f) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(good);
    f(j);
    return j.dump();
  };
  struct Case {
    std::string text;
    const char* expected;
  };
  const Case cases[] = {
      {"{", "not valid JSON"},
      {"[]", "expected a JSON object"},
      {edit([](auto& j) { j["format"] = "sinew-robot"; }), "format: not a trajectory written by 'sinew --headless simulate' (expected \"format\": \"sinew-trajectory\", got string \"sinew-robot\")"},
      {edit([](auto& j) { j.erase("format"); }), "format: not a trajectory written by 'sinew --headless simulate' (expected \"format\": \"sinew-trajectory\", got none)"},
      {edit([](auto& j) { j["version"] = 2; }), "version: written by a newer Sinew (version 2, this one reads up to 1)"},
      {edit([](auto& j) { j.erase("version"); }), "version: missing"},
      {edit([](auto& j) { j["version"] = 0; }), "version: must be >= 1, got 0"},
      {edit([](auto& j) { j.erase("steps"); }), "steps: missing"},
      {edit([](auto& j) { j["steps"] = 3; }), "states: has 3 entries but steps = 3 needs 4"},
      {edit([](auto& j) { j["com"].erase(0); }), "com: has 2 entries but steps = 2 needs 3"},
      {edit([](auto& j) { j["reports"].erase(0); }), "reports: has 1 entry but steps = 2 needs 2"},
      {edit([](auto& j) { j["states"][1].erase(0); }), "states[1]: has 134 numbers, expected 3 * nodes = 135"},
      {edit([](auto& j) { j["states"][1][0] = "x"; }), "states[1][0]: expected a number"},
      {edit([](auto& j) { j["com"][0] = {1, 2}; }), "com[0]: expected [x, y, z]"},
      {edit([](auto& j) { j["reports"][1]["status"] = "fine"; }), "reports[1].status: expected \"converged\", \"iteration limit\""},
      {edit([](auto& j) { j["reports"][0].erase("iterations"); }), "reports[0].iterations: missing"},
      {edit([](auto& j) { j["complete"] = 1; }), "complete: expected true or false"},
      {edit([](auto& j) { j["nodes"] = -1; }), "nodes: must be >= 0, got -1"},
      {edit([](auto& j) { j["dt"] = 0; }), "dt: must be > 0, got 0"},
      {edit([](auto& j) { j["reports"][0]["residual"] = -1; }), "reports[0].residual: must be >= 0, got -1"},
  };
  for (const Case& c : cases) {
    const std::string m = error_of(parse_trajectory_json(c.text, "t.json"));
    EXPECT_TRUE(contains(m, c.expected)) << c.expected << "\n  -> " << m;
    EXPECT_TRUE(contains(m, "t.json")) << m;
  }
  TempDir dir;
  EXPECT_TRUE(contains(error_of(load_trajectory(dir.file("missing.json"))), "does not exist"));
}

// ---------------------------------------------------------------- the fields

StepReport report(StepStatus status, int iterations, double residual, double seconds) {
  StepReport r;
  r.status = status;
  r.iterations = iterations;
  r.residual = residual;
  r.seconds = seconds;
  return r;
}

// every field away from its default, so that a field the writer or the reader dropped fails
TrajectoryRecord every_field_set() {
  TrajectoryRecord r;
  r.robot = "robots/box.json";
  r.robot_name = "box";
  r.dt = 0.01;
  r.nodes = 1;
  r.complete = true;
  r.requested_steps = 3;
  r.com = {Eigen::Vector3d(0.5, 1, 2), Eigen::Vector3d(0.25, 1, 2), Eigen::Vector3d(0.125, 1, 2)};
  r.reports = {report(StepStatus::kIterationLimit, 7, 0.5, 0.25), report(StepStatus::kCancelled, 2, 1e-3, 1.5)};
  r.states = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6), Eigen::Vector3d(7, 8, 9)};
  return r;
}

TEST(TrajectoryFields, EveryMemberHasAField) {
  EXPECT_EQ(field_count<TrajectoryRecord>(), member_count<TrajectoryRecord>());
}

TEST(TrajectoryFields, EveryFieldRoundTrips) {
  const TrajectoryRecord r = every_field_set();
  const Json set = write_fields(r), plain = write_fields(TrajectoryRecord{});
  for (const auto& item : set.items()) EXPECT_NE(item.value(), plain.value(item.key(), Json())) << item.key();
  const Json rep = write_fields(r.reports[0]), plain_rep = write_fields(StepReport{});
  for (const auto& item : rep.items()) EXPECT_NE(item.value(), plain_rep.value(item.key(), Json())) << item.key();

  const std::string text = trajectory_to_json(r);
  auto back = parse_trajectory_json(text, "t.json");
  ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
  EXPECT_EQ(back->robot, r.robot);
  EXPECT_EQ(back->robot_name, r.robot_name);
  EXPECT_EQ(back->dt, r.dt);
  EXPECT_EQ(back->nodes, r.nodes);
  EXPECT_EQ(back->complete, r.complete);
  EXPECT_EQ(back->requested_steps, r.requested_steps);
  EXPECT_EQ(back->com, r.com);
  EXPECT_EQ(back->states, r.states);
  ASSERT_EQ(back->reports.size(), r.reports.size());
  for (size_t k = 0; k < r.reports.size(); ++k) {
    EXPECT_EQ(back->reports[k].status, r.reports[k].status) << k;
    EXPECT_EQ(back->reports[k].iterations, r.reports[k].iterations) << k;
    EXPECT_EQ(back->reports[k].residual, r.reports[k].residual) << k;
    EXPECT_EQ(back->reports[k].seconds, r.reports[k].seconds) << k;
  }
}

TEST(TrajectoryFields, EveryStepStatusHasAWord) {
  for (int s = 0; s <= static_cast<int>(StepStatus::kCancelled); ++s) {
    const auto status = static_cast<StepStatus>(s);
    ASSERT_NE(enum_word(status), nullptr) << s;
    EXPECT_EQ(step_status_from_string(to_string(status)), status) << to_string(status);
  }
  EXPECT_EQ(step_status_from_string("fine"), std::nullopt);
}

TEST(TrajectoryFields, UnknownKeysAreRefusedByPath) {
  Json j = Json::parse(trajectory_to_json(every_field_set()));
  j["comment"] = "by hand";
  EXPECT_EQ(error_of(parse_trajectory_json(j.dump(), "t.json")),
            "t.json: comment: unknown key (expected one of: format, version, steps, robot, robot_name, dt, "
            "requested_steps, nodes, complete, com, reports, states)");
  j.erase("comment");
  j["reports"][1]["energy"] = 1.5;
  EXPECT_EQ(error_of(parse_trajectory_json(j.dump(), "t.json")),
            "t.json: reports[1].energy: unknown key (expected one of: status, iterations, residual, seconds)");
}

TEST(TrajectoryFields, WrongTypesNameThePath) {
  Json j = Json::parse(trajectory_to_json(every_field_set()));
  j["reports"][0]["iterations"] = "7";
  EXPECT_EQ(error_of(parse_trajectory_json(j.dump(), "t.json")), "t.json: reports[0].iterations: expected an integer, got string");
  j = Json::parse(trajectory_to_json(every_field_set()));
  j["robot"] = 3;
  EXPECT_EQ(error_of(parse_trajectory_json(j.dump(), "t.json")), "t.json: robot: expected a string, got number");
  j = Json::parse(trajectory_to_json(every_field_set()));
  j["com"][2] = {1, true, 3};
  EXPECT_EQ(error_of(parse_trajectory_json(j.dump(), "t.json")), "t.json: com[2][1]: expected a number, got boolean");
}

TEST(TrajectoryFields, DuplicateKeysNameTheLine) {
  std::string text = trajectory_to_json(every_field_set());
  // the second report gets a second "seconds"
  const std::string second = "\"seconds\": 1.5";
  const size_t pos = text.find(second);
  ASSERT_NE(pos, std::string::npos) << text;
  text.insert(pos + second.size(), ", \"seconds\": 2");
  const std::string where = line_column_at(text, text.rfind("\"seconds\""));
  EXPECT_EQ(where.rfind("line 18, ", 0), 0u) << text;  // one report per line, after the header and com
  std::string expected = "t.json: reports[1].seconds: duplicate key (each key may appear only once; ";
  expected += where;
  expected += ")";
  EXPECT_EQ(error_of(parse_trajectory_json(text, "t.json")), expected);
}

// as the writer before the archive wrote them: integers without ".0", null for what was not finite
TEST(TrajectoryFields, FilesWrittenBeforeTheArchiveLoad) {
  const std::string old =
      "{\n"
      "  \"format\": \"sinew-trajectory\",\n"
      "  \"version\": 1,\n"
      "  \"robot\": \"r.json\",\n"
      "  \"robot_name\": \"r\",\n"
      "  \"dt\": 0.01,\n"
      "  \"steps\": 1,\n"
      "  \"requested_steps\": 10,\n"
      "  \"nodes\": 1,\n"
      "  \"complete\": false,\n"
      "  \"com\": [\n"
      "    [0, 1, 2],\n"
      "    [null, 1, 2]\n"
      "  ],\n"
      "  \"reports\": [\n"
      "    {\"status\": \"non-finite\", \"iterations\": 3, \"residual\": null, \"seconds\": 0}\n"
      "  ],\n"
      "  \"states\": [\n"
      "    [0,1,2],\n"
      "    [null,1,2.5]\n"
      "  ]\n"
      "}\n";
  auto r = parse_trajectory_json(old, "old.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->requested_steps, 10);
  EXPECT_TRUE(std::isnan(r->com[1][0]));
  EXPECT_TRUE(std::isnan(r->states[1][0]));
  EXPECT_EQ(r->states[1][2], 2.5);
  EXPECT_EQ(r->reports[0].status, StepStatus::kNonFinite);
  EXPECT_TRUE(std::isnan(r->reports[0].residual));
  // without requested_steps (it came later): every step was asked for
  std::string older = old;
  const std::string line = "  \"requested_steps\": 10,\n";
  older.erase(older.find(line), line.size());
  auto o = parse_trajectory_json(older, "older.json");
  ASSERT_TRUE(o.ok()) << o.error().message;
  EXPECT_EQ(o->requested_steps, 1);
}

}  // namespace
}  // namespace sinew
