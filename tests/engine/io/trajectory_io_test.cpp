// Controls files (JSON, result-wrapped JSON, CSV) with every error path, matching
// controls to a robot's motors, trajectory files and ParaView animations.
#include "io/trajectory_io.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../test_robots.hpp"
#include "common/atomic_file.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("sinew_io_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(file(name), std::ios::binary) << content;
    return file(name);
  }

 private:
  fs::path path_;
};

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// the error message of a failed result, and a test failure if it succeeded
template <class T>
std::string error_of(const Result<T>& r) {
  if (r.ok()) {
    ADD_FAILURE() << "expected an error";
    return "";
  }
  return r.error().message;
}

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

TEST(ControlsJson, ModeDefaultsToContractionAndExtraKeysAreIgnored) {
  auto c = parse_controls_json(R"({"dt": 0.02, "comment": "hand made", "motors": [{"name": "m", "u": [1], "x": 2}]})");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->mode, ControlMode::kContraction);
  EXPECT_EQ(c->motors, std::vector<std::string>{"m"});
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
      {R"({"motors": []})", "dt is missing"},
      {R"({"controls": {"motors": []}})", "controls.dt is missing"},
      {R"({"dt": "fast", "motors": []})", "dt: expected a number"},
      {R"({"dt": 0, "motors": []})", "must be positive"},
      {R"({"dt": -0.01, "motors": []})", "must be positive"},
      {R"({"dt": 0.033, "mode": "speed", "motors": []})", "unknown control mode"},
      {R"({"dt": 0.033, "mode": 3, "motors": []})", "mode: expected"},
      {R"({"dt": 0.033, "motors": {"m": [1]}})", "motors: expected an array"},
      {R"({"dt": 0.033, "motors": [3]})", "motors[0]: expected an object"},
      {R"({"dt": 0.033, "motors": [{"u": [1]}]})", "motors[0].name is missing"},
      {R"({"dt": 0.033, "motors": [{"name": "", "u": [1]}]})", "motors[0].name: expected"},
      {R"({"dt": 0.033, "motors": [{"name": 7, "u": [1]}]})", "motors[0].name: expected"},
      {R"({"dt": 0.033, "motors": [{"name": "m"}]})", "motors[0].u is missing"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": 1}]})", "motors[0].u: expected an array"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": []}]})", "has no values"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": [1, "2"]}]})", "motors[0].u[1]: expected a number"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": [1, null]}]})", "motors[0].u[1]: expected a number"},
      {R"({"dt": 0.033, "motors": [{"name": "m", "u": [1]}, {"name": "m", "u": [2]}]})", "listed twice"},
      {R"({"controls": {"dt": 0.033, "motors": [{"name": "m", "u": [1e999]}]}})", "not valid JSON"},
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

// ---------------------------------------------------------------- trajectories

struct Simulated {
  std::shared_ptr<const Model> model;
  Trajectory trajectory;
};

Simulated simulate_box(int steps) {
  auto robot = testing::make_box_robot();
  Simulated s;
  s.model = testing::compile_or_die(robot.spec, robot.mesh);
  if (!s.model) return s;
  Simulator sim(s.model);
  const Eigen::VectorXd x0 = s.model->rest_positions();
  Eigen::MatrixXd u(steps, 1);
  for (int k = 0; k < steps; ++k) u(k, 0) = 0.001 * k;
  s.trajectory = rollout(sim, x0, x0, u);
  return s;
}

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
  const nlohmann::json j = nlohmann::json::parse(*text);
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
      {edit([](auto& j) { j["format"] = "sinew-robot"; }), "expected \"sinew-trajectory\""},
      {edit([](auto& j) { j.erase("format"); }), "format is missing"},
      {edit([](auto& j) { j["version"] = 2; }), "version 2 is not supported"},
      {edit([](auto& j) { j["steps"] = 3; }), "states has 3 entries but steps = 3 needs 4"},
      {edit([](auto& j) { j["com"].erase(0); }), "com has 2 entries"},
      {edit([](auto& j) { j["reports"].erase(0); }), "reports has 1 entries"},
      {edit([](auto& j) { j["states"][1].erase(0); }), "states[1] has"},
      {edit([](auto& j) { j["states"][1][0] = "x"; }), "states[1][0]: expected a number"},
      {edit([](auto& j) { j["com"][0] = {1, 2}; }), "com[0]: expected [x, y, z]"},
      {edit([](auto& j) { j["reports"][1]["status"] = "fine"; }), "reports[1].status: unknown step status"},
      {edit([](auto& j) { j["reports"][0].erase("iterations"); }), "reports[0].iterations is missing"},
      {edit([](auto& j) { j["complete"] = 1; }), "complete: expected true or false"},
      {edit([](auto& j) { j["nodes"] = -1; }), "nodes: -1 is out of range"},
  };
  for (const Case& c : cases) {
    const std::string m = error_of(parse_trajectory_json(c.text, "t.json"));
    EXPECT_TRUE(contains(m, c.expected)) << c.expected << "\n  -> " << m;
    EXPECT_TRUE(contains(m, "t.json")) << m;
  }
  TempDir dir;
  EXPECT_TRUE(contains(error_of(load_trajectory(dir.file("missing.json"))), "does not exist"));
}

// ---------------------------------------------------------------- ParaView

TEST(VtuAnimation, WritesOneFramePerStateAndACollection) {
  const Simulated s = simulate_box(3);
  ASSERT_TRUE(s.model);
  TempDir dir;
  ASSERT_TRUE(write_vtu_animation(dir.file(""), s.model->mesh, s.trajectory.states, 0.5).ok());
  for (int k = 0; k <= 3; ++k) EXPECT_TRUE(fs::exists(dir.file(vtu_frame_name(k)))) << k;
  EXPECT_EQ(vtu_frame_name(12), "frame_0012.vtu");
  auto pvd = read_file(dir.file("motion.pvd"));
  ASSERT_TRUE(pvd.ok());
  EXPECT_TRUE(contains(*pvd, "type=\"Collection\""));
  EXPECT_TRUE(contains(*pvd, "timestep=\"1.5\" group=\"\" part=\"0\" file=\"frame_0003.vtu\""));
  auto frame = read_file(dir.file("frame_0001.vtu"));
  ASSERT_TRUE(frame.ok());
  EXPECT_TRUE(contains(*frame, "Name=\"displacement\""));

  EXPECT_TRUE(contains(error_of(write_vtu_animation(dir.file("no/such"), s.model->mesh, s.trajectory.states, 0.5)),
                       "does not exist"));
  std::vector<Eigen::VectorXd> wrong = {Eigen::VectorXd::Zero(6)};
  EXPECT_TRUE(contains(error_of(write_vtu_animation(dir.file(""), s.model->mesh, wrong, 0.5)), "nodes"));
}

}  // namespace
}  // namespace sinew
