// Controls and result files with NaN, infinities, huge or out-of-range numbers and
// ragged arrays are refused with the place named; none reaches the solver.
#include <gtest/gtest.h>

#include <string>

#include "../test_robots.hpp"
#include "io/controls_io.hpp"
#include "io/result_io.hpp"

namespace sinew {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

template <class T>
std::string error_of(const Result<T>& r) {
  return r.ok() ? std::string("(accepted)") : r.error().message;
}

TEST(HostileFiles, ControlsCsvRefusesHugeAndNonFiniteValuesByLine) {
  for (const char* v : {"1e999", "-1e400", "nan", "-inf", "0x1p2000", "1e"}) {
    std::string text = "step,m\n1,0.001\n2,";
    text += v;
    text += '\n';
    const std::string m = error_of(parse_controls_csv(text, "u.csv"));
    EXPECT_TRUE(contains(m, "u.csv")) << v << ": " << m;
    EXPECT_TRUE(contains(m, "line 3")) << v << ": " << m;
  }
}

TEST(HostileFiles, ControlsJsonRefusesOverflowAndNonNumbers) {
  for (const char* v : {"1e999", "NaN", "Infinity", "\"0.1\"", "null"}) {
    std::string text = R"({"dt": 0.033, "motors": [{"name": "m0", "u": [0.001, )";
    text += v;
    text += "]}]}";
    EXPECT_FALSE(parse_controls_json(text, "u.json").ok()) << v;
  }
  for (const char* dt : {"0", "-0.033", "1e999"}) {
    std::string text = R"({"dt": )";
    text += dt;
    text += R"(, "motors": [{"name": "m0", "u": [0.001]}]})";
    EXPECT_FALSE(parse_controls_json(text, "u.json").ok()) << dt;
  }
}

TEST(HostileFiles, ContractionsBeyondTheMotorBoundsNeverReachTheSolver) {
  auto box = testing::make_box_robot();
  auto model = testing::compile_or_die(box.spec, box.mesh);
  ASSERT_TRUE(model);
  const double hi = model->motors[0].max_contraction;
  for (double v : {hi + 1e-3, 1e300, -1e300, model->motors[0].min_contraction - 1e-3}) {
    ControlSequence c;
    c.dt = model->time_step;
    c.motors = {model->motors[0].name};
    c.values = {{0.0, v}};
    auto u = match_controls(c, *model, 4, "u.json");
    ASSERT_FALSE(u.ok()) << v;
    EXPECT_TRUE(contains(u.error().message, "motor 'm0', step 2")) << u.error().message;
    EXPECT_TRUE(contains(u.error().message, "outside the motor's bounds")) << u.error().message;
  }
  ControlSequence ok;
  ok.dt = model->time_step;
  ok.motors = {model->motors[0].name};
  ok.values = {{0.0, hi}};
  EXPECT_TRUE(match_controls(ok, *model, 4, "u.json").ok());
}

ResultRecord small_result() {
  ResultRecord r;
  r.robot_name = std::string("x");
  r.dt = 0.033;
  r.motor_names = {"a"};
  r.controls = Eigen::MatrixXd::Constant(2, 1, 0.001);
  r.controls_post = r.controls;
  r.z = Eigen::VectorXd::Zero(2);
  r.keyframes = Eigen::MatrixXd::Zero(2, 2);
  r.com = {{0, 0, 0}, {0.001, 0, 0}, {0.002, 0, 0}};
  return r;
}

// replaces the first occurrence of `from` after `anchor` in the result's text
std::string edited(const std::string& anchor, const std::string& from, const std::string& to) {
  std::string t = result_to_json(small_result());
  const size_t a = t.find(anchor);
  EXPECT_NE(a, std::string::npos) << anchor;
  const size_t p = t.find(from, a);
  EXPECT_NE(p, std::string::npos) << from;
  return t.substr(0, p).append(to).append(t, p + from.size(), std::string::npos);
}

TEST(HostileFiles, ResultFilesRefuseBadNumbersAndRaggedArrays) {
  ASSERT_TRUE(parse_result_json(result_to_json(small_result())).ok());
  struct Case {
    std::string text;
    const char* expected;
  };
  const Case cases[] = {
      {edited("\"keyframes\"", "[", "[[1, 2, 3], "), "parameters.keyframes[1]: every row needs the same number of values (3)"},
      {edited("\"keyframes\"", "[", "[7, "), "keyframes"},
      {edited("\"controls\"", "0.033", "0"), "controls.dt: must be > 0, got 0 (a time step in (0, 1] seconds)"},
      {edited("\"controls\"", "0.033", "1e300"), "controls.dt"},
      {edited("\"controls\"", "0.033", "1e999"), "controls.dt: must be a finite number, got 1e999 (too large for a double; line"},
      {edited("\"com\"", "0.001", "1e300"), "com[1][0]: must be <= 1000000, got 1e+300 (a position beyond 1e6 m)"},
      {edited("\"u\"", "0.001", "\"x\""), "controls.motors[0].u[0]: expected a number, got string"},
  };
  for (const Case& c : cases) {
    const std::string m = error_of(parse_result_json(c.text, "r.json"));
    EXPECT_TRUE(contains(m, c.expected)) << m;
  }
}

}  // namespace
}  // namespace sinew
