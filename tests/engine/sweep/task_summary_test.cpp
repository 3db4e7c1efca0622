// A simulate task's summary: every field round-trips, the file as the task writes it reads
// back, and an unknown key or a wrong type is refused by its path.
#include <gtest/gtest.h>

#include "../field_test_util.hpp"
#include "sweep/task_summary.hpp"

namespace sinew {
namespace {

using testing::expect_round_trip;

SimulationSummary every_field() {
  SimulationSummary s;
  s.robot = {"tasks/0003/robot.json", "tripod", "0123456789abcdef", 0.12};
  s.trajectory = "trajectory_3.json";
  s.steps = 40;
  s.complete = true;
  s.com_start = Eigen::Vector3d(0.01, 0.05, -0.02);
  s.com_end = Eigen::Vector3d(0.03, 0.05, 0.01);
  s.speed_body_lengths_per_min = 2.5;
  s.timing.total = 1.25;
  return s;
}

TEST(TaskSummary, EveryMemberIsListedAndEveryFieldRoundTrips) {
  EXPECT_EQ(member_count<TaskRobot>(), field_count<TaskRobot>());
  EXPECT_EQ(member_count<SimulationTiming>(), field_count<SimulationTiming>());
  EXPECT_EQ(member_count<SimulationSummary>(), field_count<SimulationSummary>());
  const SimulationSummary s = every_field();
  expect_round_trip(s.robot);
  expect_round_trip(s.timing);
  expect_round_trip(s);
  auto back = parse_simulation_summary(simulation_summary_to_json(s), "result.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(*back == s);
}

// the keys and shape the simulate task has always written
TEST(TaskSummary, ReadsTheFileASimulateTaskWrites) {
  const char* text = R"({"format": "sinew-sweep-simulation", "version": 1,
    "robot": {"path": "/d/tasks/0001/robot.json", "name": "box", "hash_fnv1a64": "00ff", "body_length": 0.1},
    "trajectory": "trajectory.json", "steps": 5, "complete": false,
    "com_start": [0, 0.05, 0], "com_end": [0.001, 0.05, 0], "speed_body_lengths_per_min": 0.6,
    "timing": {"total": 0.5}})";
  auto s = parse_simulation_summary(text, "result.json");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->robot.hash, "00ff");
  EXPECT_EQ(s->steps, 5);
  EXPECT_FALSE(s->complete);
  EXPECT_EQ(s->com_end.x(), 0.001);
  EXPECT_EQ(s->speed_body_lengths_per_min, 0.6);
  EXPECT_EQ(s->timing.total, 0.5);
  const Json written = Json::parse(simulation_summary_to_json(*s));
  EXPECT_EQ(written, Json::parse(text));  // the same keys in the same order
}

TEST(TaskSummary, UnknownKeysWrongTypesAndOtherFormatsAreRefusedByPath) {
  const auto refused = [](const std::string& body, const std::string& message) {
    auto s = parse_simulation_summary(R"({"format": "sinew-sweep-simulation", "version": 1)" + body + "}", "result.json");
    ASSERT_FALSE(s.ok()) << body;
    EXPECT_EQ(s.error().message, "result.json: " + message);
  };
  refused(R"(, "robot": {"hash": "00ff"})", "robot.hash: unknown key (expected one of: path, name, hash_fnv1a64, body_length)");
  refused(R"(, "speed": 1)",
          "speed: unknown key (expected one of: format, version, robot, trajectory, steps, complete, com_start, com_end, "
          "speed_body_lengths_per_min, timing)");
  refused(R"(, "steps": "5")", "steps: expected an integer, got string");
  refused(R"(, "com_end": [0, 1])", "com_end: expected [x, y, z] in metres");
  refused(R"(, "timing": {"total": "slow"})", "timing.total: expected a number, got string");
  refused(R"(, "speed_body_lengths_per_min": null)", "speed_body_lengths_per_min: expected a number, got null");
  auto other = parse_simulation_summary(R"({"format": "sinew-result", "version": 1})", "result.json");
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.error().message,
            "result.json: format: not a simulate task's summary (expected \"format\": \"sinew-sweep-simulation\", got "
            "string \"sinew-result\")");
}

}  // namespace
}  // namespace sinew
