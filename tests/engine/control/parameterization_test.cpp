// The control parameterization (paper III-B): zero-tangent Hermite splines through
// keyframes, prep + two cycles, tendon pairs, symmetry half a period apart.
#include "control/parameterization.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../test_robots.hpp"
#include "common/atomic_file.hpp"
#include "opt/gait.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

TEST(Parameterization, PuppyParameterCountsMatchThePaper) {
  auto puppy = testing::load_shipped("puppy");
  ASSERT_TRUE(puppy);
  EXPECT_EQ(ControlParameterization(*puppy, GaitTiming{}, false).num_parameters(), 32);
  EXPECT_EQ(ControlParameterization(*puppy, GaitTiming{}, true).num_parameters(), 16);
  EXPECT_EQ(GaitTiming{}.total_steps(), 168);
}

TEST(Parameterization, SplinesPassThroughKeyframesAndRepeat) {
  auto model = testing::load_shipped("tripod");
  const GaitTiming t{24, 72, 4};
  const ControlParameterization param(*model, t, false);
  Eigen::VectorXd z(8);
  z << 0.001, 0.004, 0.002, 0.003, 0.0, 0.01, 0.005, 0.002;
  const Eigen::MatrixXd U = param.controls(z);
  ASSERT_EQ(U.rows(), 168);
  // the prep phase rises from rest to the first keyframe
  EXPECT_NEAR(U(0, 0), z[0] * hermite_blend(1.0 / 24), 1e-15);
  EXPECT_NEAR(U(23, 0), z[0], 1e-15);
  // keyframes every 18 steps of the cycle, and the two cycles are identical
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(U(23 + 18 * j, 0), z[j], 1e-15) << "keyframe " << j;
    EXPECT_NEAR(U(23 + 18 * j, 1), z[4 + j], 1e-15);
  }
  for (int k = 24; k < 96; ++k) EXPECT_NEAR(U(k, 0), U(k + 72, 0), 1e-15);
  // zero tangents: values stay within their keyframes (bounds on z are bounds on u)
  EXPECT_LE(U.col(0).maxCoeff(), z.head(4).maxCoeff() + 1e-15);
  EXPECT_GE(U.col(0).minCoeff(), 0.0);
  // du/dz is the constant matrix S: u = S z exactly
  for (int k = 1; k <= 168; ++k) EXPECT_LT((param.jacobian(k) * z - U.row(k - 1).transpose()).norm(), 1e-15);
}

TEST(Parameterization, MirrorPartnerFollowsHalfAPeriodLater) {
  auto puppy = testing::load_shipped("puppy");
  const GaitTiming t{24, 72, 4};
  const ControlParameterization param(*puppy, t, true);
  Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(param.num_parameters(), 0.001, 0.016);
  const Eigen::MatrixXd U = param.controls(z);
  for (int m = 0; m < puppy->num_motors(); ++m) {
    const int mirror = puppy->motors[m].mirror;
    ASSERT_GE(mirror, 0);
    for (int k = 24 + 36; k < 168; ++k) EXPECT_NEAR(U(k, mirror), U(k - 36, m), 1e-15) << m << " step " << k + 1;
  }
  // keyframes() and parameters_from_keyframes() invert each other
  EXPECT_LT((param.parameters_from_keyframes(param.keyframes(z)) - z).norm(), 1e-15);
  // warm-starting an asymmetric parameterization reproduces the symmetric controls
  const ControlParameterization free(*puppy, t, false);
  const Eigen::VectorXd zf = free.parameters_from_keyframes(param.keyframes(z));
  EXPECT_LT((free.controls(zf) - U).norm(), 1e-14);
}

TEST(Parameterization, BoundsComeFromTheMotors) {
  auto model = testing::load_shipped("tripod");
  ControlParameterization param(*model, GaitTiming{}, false);
  for (int p = 0; p < param.num_parameters(); ++p) {
    EXPECT_EQ(param.lower_bounds()[p], model->motors[param.parameter_motor(p)].min_contraction);
    EXPECT_EQ(param.upper_bounds()[p], model->motors[param.parameter_motor(p)].max_contraction);
  }
  param.set_uniform_bounds(0, 2);
  EXPECT_EQ(param.lower_bounds().maxCoeff(), 0);
  EXPECT_EQ(param.upper_bounds().minCoeff(), 2);
}

TEST(ZeroSlack, TakesInSlackWithoutChangingTheMotion) {
  auto model = testing::load_shipped("tripod");
  Simulator sim(model);
  const SettleResult rest = settle(sim, model->rest_positions());
  const ControlParameterization param(*model, GaitTiming{6, 12, 4}, false);
  Eigen::VectorXd z(8);
  z << -0.004, 0.006, -0.002, 0.002, 0.0, -0.005, 0.004, 0.001;  // some slack cables
  const Eigen::MatrixXd U = param.controls(z);
  const Trajectory a = rollout(sim, rest.x, rest.x, U);
  ASSERT_TRUE(a.ok());
  const Eigen::MatrixXd post = zero_slack_controls(*model, U, a.states);
  EXPECT_GT((post - U).cwiseAbs().maxCoeff(), 1e-4);            // there was slack to take in
  EXPECT_TRUE(((post - U).array() >= 0).all());
  const Trajectory b = rollout(sim, rest.x, rest.x, post);
  ASSERT_TRUE(b.ok());
  // slack cables hold no energy: the motion is the same (up to the Newton tolerance)
  double worst = 0;
  for (int k = 1; k <= a.steps(); ++k) worst = std::max(worst, (a.states[k] - b.states[k]).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-6);
}

TEST(TargetPaths, LineArcAndPolyline) {
  const GaitTiming t{4, 10, 4};
  const Eigen::Vector3d rest(0.1, 0.05, 0.02);
  TargetPath line;
  line.speed = 0.02;
  line.heading_deg = 90;  // towards +z
  auto a = target_com(line, rest, t, 0.05);
  EXPECT_EQ(a[3], rest);  // still during prep
  EXPECT_NEAR((a.back() - rest).z(), 0.02 * 20 * 0.05, 1e-12);
  EXPECT_NEAR((a.back() - rest).x(), 0.0, 1e-12);
  TargetPath arc;
  arc.kind = TargetPath::Kind::kArc;
  arc.radius = 0.1;
  arc.speed = 0.1 * (M_PI / 2) / (20 * 0.05);  // a quarter circle over the cycles
  arc.turn_left = false;
  auto b = target_com(arc, rest, t, 0.05);
  EXPECT_NEAR((b.back() - rest).x(), 0.1, 1e-12);
  EXPECT_NEAR((b.back() - rest).z(), -0.1, 1e-12);
  TargetPath poly;
  poly.kind = TargetPath::Kind::kPolyline;
  poly.speed = 0.01;
  poly.polyline = {{0, 0}, {0.005, 0}, {0.005, 0.1}};
  auto c = target_com(poly, rest, t, 0.05);
  EXPECT_NEAR((c.back() - rest).x(), 0.005, 1e-12);
  EXPECT_NEAR((c.back() - rest).z(), 0.01 * 20 * 0.05 - 0.005, 1e-12);
}

// the gaits a robot file with `gaits` as its "gaits" reads as (the shipped Puppy otherwise)
Result<std::map<std::string, GaitSettings>> parse_gaits(const std::string& gaits) {
  auto text = read_file(std::string(SINEW_SOURCE_DIR) + "/robots/puppy.json");
  if (!text) return text.error();
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(*text);
  j["gaits"] = nlohmann::ordered_json::parse(gaits);
  auto spec = parse_robot_json(j.dump());
  if (!spec) return spec.error();
  return spec->gaits;
}

TEST(Gaits, ShippedGaitsParseAndBadOnesAreNamed) {
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/puppy.json");
  ASSERT_TRUE(spec.ok());
  Result<std::map<std::string, GaitSettings>> gaits = spec->gaits;
  ASSERT_TRUE(gaits.ok()) << gaits.error().message;
  EXPECT_TRUE(gaits->count("walk") && gaits->count("incline") && gaits->count("turn"));
  EXPECT_TRUE(gaits->at("walk").symmetric);
  EXPECT_FALSE(gaits->at("turn").symmetric);
  EXPECT_GE(gaits->at("incline").incline_deg, 10.0);
  auto bad = parse_gaits(R"({"walk": {"cycle_steps": "many"}})");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("gaits.walk.cycle_steps"), std::string::npos);
  auto typo = parse_gaits(R"({"walk": {"itrations": 3}})");
  ASSERT_FALSE(typo.ok());
  EXPECT_NE(typo.error().message.find("itrations"), std::string::npos);
}

}  // namespace
}  // namespace sinew
