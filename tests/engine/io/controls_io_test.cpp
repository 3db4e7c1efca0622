// Controls files (JSON, result-wrapped JSON, CSV) with every error path, their fields
// through the archive, and matching controls to a robot's motors.
#include "io/controls_io.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "common/atomic_file.hpp"
#include "common/json_archive.hpp"
#include "io/result_io.hpp"
#include "io_test_support.hpp"

namespace sinew {
namespace {

using io_test::contains;
using io_test::error_of;
using io_test::line_column_at;
using io_test::TempDir;
namespace fs = std::filesystem;

// ---------------------------------------------------------------- JSON controls

TEST(ControlsJson, ReadsDtModeAndMotorsInFileOrder) {
  auto c = parse_controls_json(R"({"dt": 0.033, "mode": "tension",
      "motors": [{"name": "right", "u": [0.0, 0.001, 0.002]}, {"name": "left", "u": [0.5]}]})");
  ASSERT_TRUE(c.ok()) << c.error().message;
  ASSERT_TRUE(c->dt.has_value());
  EXPECT_DOUBLE_EQ(*c->dt, 0.033);
  EXPECT_EQ(c->mode, ControlMode::kTension);
  ASSERT_EQ(c->motors.size(), 2u);
  EXPECT_EQ(c->motors[0], "right");
  EXPECT_EQ(c->motors[1], "left");
  EXPECT_EQ(c->values[0], (std::vector<double>{0.0, 0.001, 0.002}));
  EXPECT_EQ(c->length(), 3);
}

TEST(ControlsJson, ModeDefaultsToContraction) {
  auto c = parse_controls_json(R"({"dt": 0.02, "motors": [{"name": "m", "u": [1]}]})");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->mode, ControlMode::kContraction);
  EXPECT_EQ(c->motors, std::vector<std::string>{"m"});
  ASSERT_EQ(c->values_post.size(), 1u);
  EXPECT_TRUE(c->values_post[0].empty());  // no u_post
}

TEST(ControlsJson, ReadsControlsWrappedInAnOptimizationResult) {
  auto c = parse_controls_json(R"({"objective": 1.5, "iterations": 40,
      "controls": {"dt": 0.033, "motors": [{"name": "m0", "u": [0.01, 0.02]}]}})");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->motors, std::vector<std::string>{"m0"});
  EXPECT_EQ(c->values[0], (std::vector<double>{0.01, 0.02}));
}

TEST(ControlsJson, EmptyMotorListIsValid) {
  auto c = parse_controls_json(R"({"dt": 0.033, "motors": []})");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->length(), 0);
}

TEST(ControlsJson, ErrorsNameTheSourceAndThePlace) {
  struct Case {
    const char* text;
    const char* expected;  // a part of the message
  };
  const Case cases[] = {
      {"{\"dt\": 0.033, \"motors\": [", "not valid JSON"},
      {"[1, 2]", "expected a JSON object"},
      {R"({"dt": 0.033})", "neither a 'motors' array nor a 'controls' object"},
      {R"({"controls": [1]})", "controls: expected an object"},
      {R"({"motors": []})", "dt: missing (the time step the controls were made for"},
      {R"({"controls": {"motors": []}})", "controls.dt: missing"},
      {R"({"dt": "fast", "motors": []})", "dt: expected a number"},
      {R"({"dt": 0, "motors": []})", "dt: must be > 0, got 0 (the time step the controls were made for)"},
      {R"({"dt": -0.01, "motors": []})", "dt: must be > 0, got -0.01"},
      {R"({"dt": 0.033, "mode": "speed", "motors": []})", "mode: expected \"contraction\" or \"tension\", got string \"speed\""},
      {R"({"dt": 0.033, "mode": 3, "motors": []})", "mode: expected"},
      {R"({"dt": 0.033, "motors": {"m": [1]}})", "motors: expected an array"},
      {R"({"dt": 0.033, "motors": [3]})", "motors[0]: expected an object"},
      {R"({"dt": 0.033, "motors": [{"u": [1]}]})", "motors[0].name: missing"},
      {R"({"dt": 0.033, "motors": [{"name": "", "u": [1]}]})", "motors[0].name: must not be empty"},
      {R"({"dt": 0.033, "motors": [{"name": 7, "u": [1]}]})", "motors[0].name: expected"},
      {R"({"dt": 0.033, "motors": [{"name": "m"}]})", "motors[0].u: missing"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": 1}]})", "motors[0].u: expected an array"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": []}]})", "motors[0].u: motor 'm' has no values"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": [1, "2"]}]})", "motors[0].u[1]: expected a number"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": [1, null]}]})", "motors[0].u[1]: expected a number"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": [1]}, {"name": "m", "u": [2]}]})", "motors[1].name: motor 'm' is listed twice"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": [1, 2], "u_post": [1]}]})", "motors[0].u_post: motor 'm' has 1 values, its u 2"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": [1], "u_post": [null]}]})", "motors[0].u_post[0]: expected a number, got null"},
      {R"({"controls": {"dt": 0.033, "motors": [{"name": "m", "u": [1e999]}]}})",
       "controls.motors[0].u[0]: must be a finite number, got 1e999 (too large for a double; line 1"},
  };
  for (const Case& c : cases) {
    auto r = parse_controls_json(c.text, "gait.json");
    const std::string m = error_of(r);
    EXPECT_TRUE(contains(m, c.expected)) << c.text << "\n  -> " << m;
    EXPECT_TRUE(contains(m, "gait.json")) << m;
    if (!r.ok()) {
      EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
    }
  }
}

// ---------------------------------------------------------------- the fields

// every field away from its default, so that a field the writer or the reader dropped fails
ControlsFile every_field_set() {
  ControlsFile f;
  f.dt = 0.02;
  f.mode = ControlMode::kTension;
  MotorControls a;
  a.name = "left";
  a.u = {0.5, 1.5, 2.5};
  a.u_post = std::vector<double>{0.25, 1.25, 2.25};
  MotorControls b;
  b.name = "right";
  b.u = {-1e-3};
  f.motors = {a, b};
  return f;
}

TEST(ControlsFields, EveryMemberHasAField) {
  EXPECT_EQ(field_count<ControlsFile>(), member_count<ControlsFile>());
  EXPECT_EQ(field_count<MotorControls>(), member_count<MotorControls>());
}

TEST(ControlsFields, EveryFieldRoundTrips) {
  const ControlsFile f = every_field_set();
  // each field the test sets is away from its default
  const Json set = write_fields(f), plain = write_fields(ControlsFile{});
  for (const auto& item : set.items()) EXPECT_NE(item.value(), plain.value(item.key(), Json())) << item.key();
  const Json motor = write_fields(f.motors[0]), plain_motor = write_fields(MotorControls{});
  for (const auto& item : motor.items()) EXPECT_NE(item.value(), plain_motor.value(item.key(), Json())) << item.key();
  EXPECT_EQ(motor.size(), 3u);  // name, u, u_post

  const std::string text = controls_to_json(control_sequence_of(f));
  auto back = parse_controls_json(text, "u.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(controls_file_of(*back) == f) << text;
  EXPECT_EQ(back->values_post[0], (std::vector<double>{0.25, 1.25, 2.25}));
  EXPECT_TRUE(back->values_post[1].empty());
  // and wrapped in a larger object, as a result file stores it
  std::string result = R"({"objective": 1, "controls": )";
  result += write_fields(f).dump();
  result += "}";
  auto wrapped = parse_controls_json(result, "r.json");
  ASSERT_TRUE(wrapped.ok()) << wrapped.error().message;
  EXPECT_TRUE(controls_file_of(*wrapped) == f);
}

TEST(ControlsFields, WritesARecordPerMotor) {
  ControlSequence seq;
  seq.dt = 0.033;
  seq.motors = {"m0", "m1"};
  seq.values = {{0.0, 0.001}, {0.5}};
  EXPECT_EQ(controls_to_json(seq),
            "{\n"
            "  \"dt\": 0.033,\n"
            "  \"mode\": \"contraction\",\n"
            "  \"motors\": [\n"
            "    {\"name\": \"m0\", \"u\": [0.0, 0.001]},\n"
            "    {\"name\": \"m1\", \"u\": [0.5]}\n"
            "  ]\n"
            "}\n");
}

TEST(ControlsFields, UnknownKeysAreRefusedByPath) {
  EXPECT_EQ(error_of(parse_controls_json(R"({"dt": 0.02, "comment": "hand made", "motors": []})", "u.json")),
            "u.json: comment: unknown key (expected one of: dt, mode, motors)");
  EXPECT_EQ(error_of(parse_controls_json(R"({"dt": 0.02, "motors": [{"name": "m", "u": [1], "x": 2}]})", "u.json")),
            "u.json: motors[0].x: unknown key (expected one of: name, u, u_post)");
  EXPECT_EQ(error_of(parse_controls_json(R"({"objective": 1, "controls": {"dt": 0.02, "motors": [], "dt_s": 1}})", "r.json")),
            "r.json: controls.dt_s: unknown key (expected one of: dt, mode, motors)");
  // a result's own keys around "controls" are the result reader's business
  EXPECT_TRUE(parse_controls_json(R"({"objective": 1, "anything": {"x": [1]}, "controls": {"dt": 0.02, "motors": []}})").ok());
}

TEST(ControlsFields, WrongTypesNameThePath) {
  EXPECT_EQ(error_of(parse_controls_json(R"({"dt": 0.02, "motors": [{"name": "m", "u": [1, "2"]}]})", "u.json")),
            "u.json: motors[0].u[1]: expected a number, got string");
  EXPECT_EQ(error_of(parse_controls_json(R"({"dt": 0.02, "motors": [{"name": "m", "u": [1], "u_post": "x"}]})", "u.json")),
            "u.json: motors[0].u_post: expected an array, got string");
  EXPECT_EQ(error_of(parse_controls_json(R"({"controls": {"dt": true, "motors": []}})", "r.json")),
            "r.json: controls.dt: expected a number, got boolean");
}

TEST(ControlsFields, DuplicateKeysNameTheLine) {
  const std::string text =
      "{\n"
      "  \"dt\": 0.02,\n"
      "  \"motors\": [\n"
      "    {\"name\": \"a\", \"u\": [1]},\n"
      "    {\"name\": \"b\", \"u\": [1], \"u\": [2]}\n"
      "  ]\n"
      "}\n";
  const std::string where = line_column_at(text, text.rfind("\"u\""));
  EXPECT_EQ(where, "line 5, column 29");
  std::string expected = "u.json: motors[1].u: duplicate key (each key may appear only once; ";
  expected += where;
  expected += ")";
  EXPECT_EQ(error_of(parse_controls_json(text, "u.json")), expected);
  // inside a result's "controls", with the path from the top
  std::string wrapped = "{\"objective\": 1,\n\"controls\": ";
  wrapped += text;
  wrapped += "}";
  EXPECT_EQ(error_of(parse_controls_json(wrapped, "r.json")).rfind("r.json: controls.motors[1].u: duplicate key", 0), 0u);
}

// every controls file the project ships or keeps as a fuzzing seed still reads
TEST(ControlsFields, ShippedFilesLoad) {
  const std::string root = SINEW_SOURCE_DIR;
  auto result = load_controls(root + "/robots/puppy_walk_result.json");
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ(result->motors.size(), 8u);
  EXPECT_EQ(result->values_post.size(), 8u);
  EXPECT_EQ(result->values_post[0].size(), result->values[0].size());
  auto full = load_result(root + "/robots/puppy_walk_result.json");  // its reader reads "controls" with this one
  EXPECT_TRUE(full.ok()) << full.error().message;
  auto csv = load_controls(root + "/robots/puppy_demo_controls.csv");
  ASSERT_TRUE(csv.ok()) << csv.error().message;
  EXPECT_EQ(csv->motors.size(), 8u);
  // the fuzzer's seeds: the first byte picks the reader (0 CSV, 1 JSON, 2 result), the rest is the file
  for (const char* name : {"u.json", "wrapped.json", "result.json", "u.csv"}) {
    auto bytes = read_file(root + "/fuzz/corpus/controls/" + name);
    ASSERT_TRUE(bytes.ok() && !bytes->empty()) << name;
    const std::string text = bytes->substr(1);
    const auto problem = [&](const auto& r) { return r.ok() ? std::string() : r.error().message; };
    switch (static_cast<unsigned char>((*bytes)[0]) % 3) {
      case 0: EXPECT_EQ(problem(parse_controls_csv(text, name)), "") << name; break;
      case 1: EXPECT_EQ(problem(parse_controls_json(text, name)), "") << name; break;
      default: EXPECT_EQ(problem(parse_result_json(text, name)), "") << name; break;
    }
  }
  // and as the controls writer wrote them before the archive (integers without ".0")
  auto old = parse_controls_json(
      "{\n  \"dt\": 0.033,\n  \"mode\": \"tension\",\n  \"motors\": [\n    {\"name\": \"m0\", \"u\": [0, 0.001, 2]}\n  ]\n}\n");
  ASSERT_TRUE(old.ok()) << old.error().message;
  EXPECT_EQ(old->values[0], (std::vector<double>{0, 0.001, 2}));
}

// ---------------------------------------------------------------- CSV controls

TEST(ControlsCsv, ReadsHeaderAndRows) {
  auto c = parse_controls_csv("step,left,right\n0,0.0,0.01\n1,0.001,0.02\n2,0.002,0.03\n");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_FALSE(c->dt.has_value());
  EXPECT_EQ(c->motors, (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(c->values[0], (std::vector<double>{0.0, 0.001, 0.002}));
  EXPECT_EQ(c->values[1], (std::vector<double>{0.01, 0.02, 0.03}));
  EXPECT_EQ(c->length(), 3);
}

TEST(ControlsCsv, AcceptsOneBasedStepsCrlfCommentsSpacesAndQuotes) {
  auto c = parse_controls_csv("# exported\r\n\"step\", \"m 0\" \r\n\r\n1, 1e-3\r\n2 ,+2.5e-3\r\n");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->motors, std::vector<std::string>{"m 0"});
  EXPECT_EQ(c->values[0], (std::vector<double>{1e-3, 2.5e-3}));
}

TEST(ControlsCsv, ErrorsNameTheLine) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"", "the file is empty"},
      {"# only a comment\n", "the file is empty"},
      {"time,m\n0,1\n", "line 1: the header must start with 'step'"},
      {"step,m,m\n0,1,2\n", "line 1: motor 'm' has two columns"},
      {"step,,m\n0,1,2\n", "line 1: column 2 has no motor name"},
      {"step,m\n", "no rows"},
      {"step,m\n0,1,2\n", "line 2: expected 2 values"},
      {"step,m,n\n0,1\n", "line 2: expected 3 values"},
      {"step,m\n0.5,1\n", "line 2: the step column must be an integer"},
      {"step,m\n5,1\n", "line 2: the first row must be step 0 or 1"},
      {"step,m\n0,1\n1,2\n3,3\n", "line 4: expected step 2, got 3"},
      {"step,m\n0,1\n0,2\n", "line 3: expected step 1, got 0"},
      {"step,m\n0,abc\n", "line 2: the value for motor 'm' is not a finite number: 'abc'"},
      {"step,m\n0,nan\n", "not a finite number"},
      {"step,m\n0,inf\n", "not a finite number"},
      {"step,m\n0,\n", "not a finite number"},
      {"step,m\n0,1.5x\n", "not a finite number"},
  };
  for (const Case& c : cases) {
    auto r = parse_controls_csv(c.text, "gait.csv");
    const std::string m = error_of(r);
    EXPECT_TRUE(contains(m, c.expected)) << c.text << "\n  -> " << m;
    EXPECT_TRUE(contains(m, "gait.csv")) << m;
  }
}

// ---------------------------------------------------------------- files

TEST(LoadControls, PicksTheFormatByExtension) {
  TempDir dir;
  auto csv = load_controls(dir.write("u.CSV", "step,m\n0,0.25\n"));
  ASSERT_TRUE(csv.ok()) << csv.error().message;
  EXPECT_EQ(csv->values[0], std::vector<double>{0.25});
  auto json = load_controls(dir.write("u.json", R"({"dt": 0.01, "motors": [{"name": "m", "u": [0.5]}]})"));
  ASSERT_TRUE(json.ok()) << json.error().message;
  EXPECT_EQ(json->values[0], std::vector<double>{0.5});
  // a CSV with the wrong extension is read as JSON and says what a controls file looks like
  const std::string m = error_of(load_controls(dir.write("u.txt", "step,m\n0,1\n")));
  EXPECT_TRUE(contains(m, "not valid JSON")) << m;
  EXPECT_TRUE(contains(m, "CSV with the header")) << m;
}

TEST(LoadControls, MissingEmptyAndFolderPathsAreErrors) {
  TempDir dir;
  auto missing = load_controls(dir.file("nope.json"));
  EXPECT_TRUE(contains(error_of(missing), "does not exist"));
  if (!missing.ok()) {
    EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  }
  EXPECT_TRUE(contains(error_of(load_controls(dir.write("empty.json", "  \n"))), "empty"));
  fs::create_directories(dir.file("folder.json"));
  EXPECT_TRUE(contains(error_of(load_controls(dir.file("folder.json"))), "folder"));
}

// ---------------------------------------------------------------- matching to a robot

TEST(MatchControls, OrdersByRobotMotorsAndHoldsTheLastValue) {
  auto c = parse_controls_json(R"({"dt": 0.033, "motors": [{"name": "b", "u": [1, 2, 3]}, {"name": "a", "u": [9]}]})");
  ASSERT_TRUE(c.ok());
  auto u = match_controls(*c, {"a", "b"}, 0.033, 5);
  ASSERT_TRUE(u.ok()) << u.error().message;
  ASSERT_EQ(u->rows(), 5);
  ASSERT_EQ(u->cols(), 2);
  for (int k = 0; k < 5; ++k) EXPECT_EQ((*u)(k, 0), 9.0);
  EXPECT_EQ((*u)(0, 1), 1.0);
  EXPECT_EQ((*u)(2, 1), 3.0);
  EXPECT_EQ((*u)(4, 1), 3.0);
  // fewer steps than the file: truncated
  auto short_u = match_controls(*c, {"a", "b"}, 0.033, 2);
  ASSERT_TRUE(short_u.ok());
  EXPECT_EQ(short_u->rows(), 2);
}

TEST(MatchControls, CsvHasNoDtToCheck) {
  auto c = parse_controls_csv("step,m\n1,0.5\n");
  ASSERT_TRUE(c.ok());
  auto u = match_controls(*c, {"m"}, 0.01, 3);
  ASSERT_TRUE(u.ok()) << u.error().message;
  EXPECT_EQ((*u)(2, 0), 0.5);
}

TEST(MatchControls, UnknownMissingAndDtMismatchAreExplained) {
  auto c = parse_controls_json(R"({"dt": 0.02, "motors": [{"name": "front", "u": [1]}]})");
  ASSERT_TRUE(c.ok());
  std::string m = error_of(match_controls(*c, {"front"}, 0.033, 4, "gait.json"));
  EXPECT_TRUE(contains(m, "gait.json")) << m;
  EXPECT_TRUE(contains(m, "dt = 0.02")) << m;
  EXPECT_TRUE(contains(m, "0.033")) << m;
  EXPECT_TRUE(contains(m, "time_step")) << m;

  m = error_of(match_controls(*c, {"left", "right"}, 0.02, 4, "gait.json"));
  EXPECT_TRUE(contains(m, "motor 'front' is not in the robot")) << m;
  EXPECT_TRUE(contains(m, "'left', 'right'")) << m;

  m = error_of(match_controls(*c, {"front", "back"}, 0.02, 4, "gait.json"));
  EXPECT_TRUE(contains(m, "no values for the robot's motor 'back'")) << m;

  m = error_of(match_controls(*c, {"front"}, 0.02, -1, "gait.json"));
  EXPECT_TRUE(contains(m, "negative")) << m;
}

TEST(MatchControls, UsesTheModelsMotorsAndTimeStep) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  auto c = parse_controls_csv("step,m0\n0,0.001\n1,0.002\n");
  ASSERT_TRUE(c.ok());
  auto u = match_controls(*c, *model, 3);
  ASSERT_TRUE(u.ok()) << u.error().message;
  EXPECT_EQ(u->cols(), 1);
  EXPECT_EQ((*u)(2, 0), 0.002);

  // round trip through controls_to_json
  const ControlSequence seq = make_control_sequence(*model, *u);
  auto back = parse_controls_json(controls_to_json(seq));
  ASSERT_TRUE(back.ok()) << back.error().message;
  auto u2 = match_controls(*back, *model, 3);
  ASSERT_TRUE(u2.ok()) << u2.error().message;
  EXPECT_EQ(*u2, *u);
}

}  // namespace
}  // namespace sinew
