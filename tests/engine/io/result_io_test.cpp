// Result files round-trip and refuse what is not a result.
#include "io/result_io.hpp"

#include <gtest/gtest.h>

namespace sinew {
namespace {

ResultRecord sample() {
  ResultRecord r;
  r.robot_path = "robots/x.json";
  r.robot_name = std::string("robot-x");
  r.robot_hash = fnv1a_hex("abc");
  r.gait_name = "walk";
  r.gait = GaitSettings{};
  r.gait->name = "walk";
  r.gait->timing.prep_steps = 2;
  r.dt = 0.033;
  r.motor_names = {"a", "b"};
  r.controls = Eigen::MatrixXd::Random(3, 2);
  r.controls_post = r.controls.array() + 0.001;
  r.z = Eigen::VectorXd::Random(4);
  r.keyframes = Eigen::MatrixXd::Random(2, 2);
  r.com = {{0, 1, 2}, {3, 4, 5}};
  r.target = {{0.5, 1, 2}};
  r.speed_body_lengths_per_min = 6.5;
  r.objective = 0.25;
  IterationReport it;
  it.iteration = 1;
  it.objective = 0.25;
  it.seconds = 1.5;
  r.iterations = {it};
  return r;
}

TEST(ResultIo, RoundTrip) {
  const ResultRecord r = sample();
  auto back = parse_result_json(result_to_json(r));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->robot_hash, r.robot_hash);
  EXPECT_EQ(back->motor_names, r.motor_names);
  EXPECT_EQ((back->controls - r.controls).norm(), 0.0);
  EXPECT_EQ((back->controls_post - r.controls_post).norm(), 0.0);
  EXPECT_EQ((back->keyframes - r.keyframes).norm(), 0.0);
  ASSERT_EQ(back->com.size(), 2u);
  EXPECT_EQ(back->com[1], r.com[1]);
  ASSERT_EQ(back->target.size(), 1u);
  EXPECT_DOUBLE_EQ(back->speed_body_lengths_per_min, 6.5);
  ASSERT_EQ(back->iterations.size(), 1u);
  EXPECT_DOUBLE_EQ(back->iterations[0].seconds, 1.5);
}

// every field written for an iteration and the whole gait come back
TEST(ResultIo, RoundTripKeepsEveryIterationFieldAndTheGait) {
  ResultRecord r = sample();
  IterationReport it;
  it.iteration = 3;
  it.objective = 0.125;
  it.com = 0.1;
  it.slack = 0.025;
  it.step_norm = 1.0 / 3;
  it.gradient_norm = 2.5e-7;
  it.line_search_trials = 4;
  it.failed_rollouts = 2;
  it.seconds = 1.75;
  it.rollout_seconds = 0.3;
  it.sensitivity_seconds = 0.6;
  it.accepted = true;
  it.quasi_newton = true;
  it.stage = 2;
  it.stages = 3;
  it.stage_turn_deg = -60.5;
  r.iterations.push_back(it);
  GaitSettings& g = *r.gait;
  g.description = "a \"described\" gait";
  g.mode = ControlMode::kContraction;
  g.target.kind = TargetPath::Kind::kPolyline;
  g.target.polyline = {{0, 0}, {0.05, 0.01}};
  g.initial_keyframes = {{"a", {0.001, 0.002, 0.003, 0.004}}};
  g.warm_start = "other";
  g.iterations = 33;
  auto back = parse_result_json(result_to_json(r));
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->iterations.size(), 2u);
  const IterationReport& b = back->iterations[1];
  EXPECT_EQ(b.iteration, it.iteration);
  EXPECT_EQ(b.objective, it.objective);
  EXPECT_EQ(b.com, it.com);
  EXPECT_EQ(b.slack, it.slack);
  EXPECT_EQ(b.step_norm, it.step_norm);
  EXPECT_EQ(b.gradient_norm, it.gradient_norm);
  EXPECT_EQ(b.line_search_trials, it.line_search_trials);
  EXPECT_EQ(b.failed_rollouts, it.failed_rollouts);
  EXPECT_EQ(b.seconds, it.seconds);
  EXPECT_EQ(b.rollout_seconds, it.rollout_seconds);
  EXPECT_EQ(b.sensitivity_seconds, it.sensitivity_seconds);
  EXPECT_EQ(b.accepted, it.accepted);
  EXPECT_EQ(b.quasi_newton, it.quasi_newton);
  EXPECT_EQ(b.stage, it.stage);
  EXPECT_EQ(b.stages, it.stages);
  EXPECT_EQ(b.stage_turn_deg, it.stage_turn_deg);
  ASSERT_TRUE(back->gait.has_value());
  EXPECT_TRUE(*back->gait == g);
  EXPECT_EQ(back->gait_name, "walk");
  // a result file written without gait settings has none
  r.gait.reset();
  back = parse_result_json(result_to_json(r));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_FALSE(back->gait.has_value());
}

// the continuation's report comes back, its stages in order; a file without one has none
TEST(ResultIo, RoundTripKeepsTheContinuation) {
  ResultRecord r = sample();
  ContinuationReport c;
  c.direct_objective = 3.75;
  c.direct_heading_change_deg = -74.25;
  c.direct_seconds = 130.5;
  c.kept = true;
  c.failure = "a \"quoted\" reason";
  c.stages = {{-29.75, 12, 0.5, -27.25, 61.5}, {-59.5, 7, 0.75, -55.125, 40.25}, {-89.25, 60, 3.0, -78.125, 300.5}};
  r.continuation = c;
  auto back = parse_result_json(result_to_json(r));
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_TRUE(back->continuation.has_value());
  const ContinuationReport& b = *back->continuation;
  EXPECT_EQ(b.direct_objective, c.direct_objective);
  EXPECT_EQ(b.direct_heading_change_deg, c.direct_heading_change_deg);
  EXPECT_EQ(b.direct_seconds, c.direct_seconds);
  EXPECT_EQ(b.kept, c.kept);
  EXPECT_EQ(b.failure, c.failure);
  ASSERT_EQ(b.stages.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(b.stages[i].target_turn_deg, c.stages[i].target_turn_deg);
    EXPECT_EQ(b.stages[i].iterations, c.stages[i].iterations);
    EXPECT_EQ(b.stages[i].objective, c.stages[i].objective);
    EXPECT_EQ(b.stages[i].heading_change_deg, c.stages[i].heading_change_deg);
    EXPECT_EQ(b.stages[i].seconds, c.stages[i].seconds);
  }
  // stages that are not objects are refused, with where
  std::string text = result_to_json(r);
  const std::string key = "\"stages\": [";
  const size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + key.size(), "3,");
  back = parse_result_json(text);
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.error().message.find("report.continuation.stages"), std::string::npos) << back.error().message;
  r.continuation.reset();
  back = parse_result_json(result_to_json(r));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_FALSE(back->continuation.has_value());
}

TEST(ResultIo, RefusesOtherFilesAndBadNumbers) {
  EXPECT_FALSE(parse_result_json("{}").ok());
  EXPECT_FALSE(parse_result_json("not json").ok());
  std::string text = result_to_json(sample());
  const auto pos = text.find("\"u\"");
  ASSERT_NE(pos, std::string::npos);
  text.replace(text.find('[', pos), 1, "[null,");
  EXPECT_FALSE(parse_result_json(text).ok());
}

TEST(ResultIo, HashIsStable) {
  EXPECT_EQ(fnv1a_hex(""), "cbf29ce484222325");  // FNV-1a 64 offset basis
  EXPECT_NE(fnv1a_hex("a"), fnv1a_hex("b"));
}

}  // namespace
}  // namespace sinew

namespace sinew {
namespace {

// every member of a result set away from its default
ResultRecord full_result() {
  ResultRecord r = sample();
  r.mode = ControlMode::kTension;
  r.symmetric = true;
  r.iterations[0].terms = {{"com", 0.2}, {"slack", 0.05}};
  r.iterations[0].accepted = true;
  r.stop_reason = "converged";
  r.rollout_seconds = 1;
  r.sensitivity_seconds = 2;
  r.iteration_seconds = 3;
  r.total_seconds = 4;
  r.heading_change_deg = 5;
  r.body_length = 0.12;
  r.objective_terms = {{"com", 0.2}, {"slack", 0.05}};
  r.speed_cycles_1_2 = 6;
  r.speed_cycles_3_4 = 7;
  r.target_heading_change_deg = 8;
  r.heading_error_deg = 9;
  r.max_tilt_deg = 10;
  r.settle_speed = 1e-4;
  r.settle_note = "crept";
  r.discovery_seconds = 11;
  r.discovery_evaluations = 12;
  r.discovery_origin = "phase 0.25";
  r.verdict = "walks";
  ContinuationReport c;
  c.direct_objective = 1;
  c.stages = {ContinuationStage{30, 2, 0.5, 29, 1.5}};
  c.kept = true;
  c.failure = "none";
  r.continuation = c;
  return r;
}

TEST(ResultIo, EveryFieldIsListedAndRoundTrips) {
  // the motors' view covers three members (names, u, u_post): a member without its line fails here
  EXPECT_EQ(member_count<ResultRecord>(), field_count<ResultRecord>() + 2);
  const ResultRecord r = full_result();
  const std::string text = result_to_json(r);
  auto back = parse_result_json(text);
  ASSERT_TRUE(back.ok()) << back.error().message;
  // a field the reader dropped would come back at its default and be written differently
  EXPECT_EQ(result_to_json(*back), text);
  EXPECT_EQ(back->mode, ControlMode::kTension);
  EXPECT_EQ(back->iterations[0].terms, r.iterations[0].terms);
  EXPECT_EQ(back->total_seconds, 4);  // the timing block is read back too
  EXPECT_TRUE(back->continuation == r.continuation);
  EXPECT_EQ(back->controls_post.rows(), 3);
  EXPECT_EQ((back->controls_post - r.controls_post).norm(), 0.0);
}

TEST(ResultIo, StrictReadingNamesTheFieldPath) {
  const std::string text = result_to_json(full_result());
  const auto error_with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t p = t.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    t.replace(p, from.size(), to);
    auto r = parse_result_json(t, "r.json");
    return r.ok() ? std::string("(read)") : r.error().message;
  };
  EXPECT_EQ(error_with("\"stop_reason\"", "\"stop_raeson\""),
            "r.json: stop_raeson: unknown key (expected one of: format, version, robot, gait, iterations, stop_reason, "
            "objective, timing, com, target_com, speed_body_lengths_per_min, heading_change_deg, objective_terms, "
            "report, parameters, controls)");
  EXPECT_EQ(error_with("\"verdict\": \"walks\"", "\"verdict\": 3"), "r.json: report.verdict: expected a string, got number");
  EXPECT_EQ(error_with("\"kept\"", "\"kept\": 1, \"kept\"").rfind(
                "r.json: report.continuation.kept: duplicate key (each key may appear only once; line ", 0),
            0u);
  EXPECT_EQ(error_with("\"sinew-result\"", "\"sinew-trajectory\""),
            "r.json: format: not a Sinew result file (expected \"format\": \"sinew-result\", got string \"sinew-trajectory\")");
}

TEST(ResultIo, TheShippedResultLoads) {
  auto r = load_result(std::string(SINEW_SOURCE_DIR) + "/robots/puppy_walk_result.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->motor_names.size(), 8u);
  EXPECT_GT(r->speed_body_lengths_per_min, 8);
  EXPECT_GT(r->total_seconds, 0);
}

}  // namespace
}  // namespace sinew
