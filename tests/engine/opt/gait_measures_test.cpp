// The figures a gait is judged by, against trajectories whose answer is known by
// hand: rigid motions of a small box robot (every node translated or rotated the
// same way), so the COM speed, the heading change and the tilt are exact.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "../test_robots.hpp"
#include "opt/optimizer.hpp"

namespace sinew {
namespace {

// a trajectory of prep + `cycles` cycles whose state k is pose(k) applied to the rest shape
template <class Pose>
Trajectory rigid_trajectory(const Model& m, const GaitTiming& t, int cycles, Pose pose) {
  Trajectory tr;
  const Eigen::VectorXd X = m.rest_positions();
  const Eigen::Vector3d c = center_of_mass(m, X);
  const int K = t.prep_steps + cycles * t.cycle_steps;
  for (int k = 0; k <= K; ++k) {
    const Eigen::Isometry3d T = pose(k);
    Eigen::VectorXd x(X.size());
    for (int i = 0; i < m.num_nodes(); ++i) x.segment<3>(3 * i) = T * (X.segment<3>(3 * i) - c) + c;
    tr.states.push_back(x);
  }
  tr.initial_prev = tr.states[0];
  tr.controls = Eigen::MatrixXd::Zero(K, m.num_motors());
  tr.reports.resize(K);
  return tr;
}

GaitTiming timing() {
  GaitTiming t;
  t.prep_steps = 10;
  t.cycle_steps = 20;
  return t;
}

TEST(GaitMeasures, SpeedIsCyclicDisplacementPerMinuteInBodyLengths) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  const Model& m = *model;
  const GaitTiming t = timing();
  // 3 mm per step forward during the cycles, 1 mm per step sideways (+z), nothing in the prep
  auto pose = [&](int k) {
    const int cyc = std::max(0, k - t.prep_steps);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.003 * cyc, 0, 0.001 * cyc);
    return T;
  };
  const Trajectory tr = rigid_trajectory(m, t, 2, pose);
  const double seconds = 2 * t.cycle_steps * m.time_step;
  TargetPath line;
  const double along = 0.003 * 2 * t.cycle_steps / m.body_length / seconds * 60;
  EXPECT_NEAR(speed_body_lengths_per_minute(m, tr, t, &line), along, 1e-9 * along);
  const double planar = std::hypot(0.003, 0.001) * 2 * t.cycle_steps / m.body_length / seconds * 60;
  EXPECT_NEAR(speed_body_lengths_per_minute(m, tr, t), planar, 1e-9 * planar);
  line.heading_deg = 90;  // progress along +z only
  EXPECT_NEAR(speed_body_lengths_per_minute(m, tr, t, &line), along / 3, 1e-9 * along);
}

TEST(GaitMeasures, SustainedSpeedComparesCyclesThreeFourWithOneTwo) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  const Model& m = *model;
  const GaitTiming t = timing();
  // 2 mm per step in cycles 1-2, 1 mm per step in cycles 3-4: half the speed
  auto pose = [&](int k) {
    const int a = std::clamp(k - t.prep_steps, 0, 2 * t.cycle_steps);
    const int b = std::max(0, k - t.prep_steps - 2 * t.cycle_steps);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.002 * a + 0.001 * b, 0, 0);
    return T;
  };
  const Trajectory tr = rigid_trajectory(m, t, 4, pose);
  TargetPath line;
  const double v12 = 0.002 / m.time_step / m.body_length * 60;
  EXPECT_NEAR(speed_over_cycles(m, tr, t, 1, 2, &line), v12, 1e-9 * v12);
  EXPECT_NEAR(speed_over_cycles(m, tr, t, 3, 4, &line), v12 / 2, 1e-9 * v12);
  EXPECT_EQ(speed_over_cycles(m, tr, t, 3, 5, &line), 0) << "beyond the trajectory";
  // the four-cycle controls repeat the cycle
  Eigen::MatrixXd u(t.total_steps(), 1);
  for (int k = 0; k < u.rows(); ++k) u(k, 0) = k < t.prep_steps ? -1 : (k - t.prep_steps) % t.cycle_steps;
  const Eigen::MatrixXd four = repeat_cycles(u, t, 4);
  ASSERT_EQ(four.rows(), t.prep_steps + 4 * t.cycle_steps);
  for (int k = t.prep_steps; k < four.rows(); ++k) EXPECT_EQ(four(k, 0), (k - t.prep_steps) % t.cycle_steps);
}

TEST(GaitMeasures, HeadingChangeAndTiltOfRigidRotations) {
  auto robot = testing::make_box_robot();
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  const Model& m = *model;
  const GaitTiming t = timing();
  // a right turn of 30 degrees over the cycles (y up, z to the left: +30 degrees about +y takes
  // x towards -z), and a 10 degree roll
  auto pose = [&](int k) {
    const double f = std::clamp(double(k - t.prep_steps) / (2 * t.cycle_steps), 0.0, 1.0);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(30 * M_PI / 180 * f, Eigen::Vector3d::UnitY()).toRotationMatrix();
    return T;
  };
  const Trajectory tr = rigid_trajectory(m, t, 2, pose);
  EXPECT_NEAR(heading_change_deg(m, tr, t), -30, 1e-6);
  EXPECT_NEAR(tilt_deg(m, tr.states.back()), 0, 1e-6) << "a turn is not a tilt";
  Eigen::VectorXd rolled(m.num_dofs());
  const Eigen::VectorXd X = m.rest_positions();
  const Eigen::Vector3d c = center_of_mass(m, X);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (int i = 0; i < m.num_nodes(); ++i) rolled.segment<3>(3 * i) = R * (X.segment<3>(3 * i) - c) + c;
  EXPECT_NEAR(tilt_deg(m, rolled), 10, 1e-6);
  // the target's own heading change: a quarter circle to the right covered in the two cycles
  TargetPath arc;
  arc.kind = TargetPath::Kind::kArc;
  arc.speed = 0.01;
  arc.radius = arc.speed * 2 * t.cycle_steps * m.time_step / (M_PI / 2);
  EXPECT_NEAR(target_heading_change_deg(arc, t, m.time_step), -90, 1e-9);
}

}  // namespace
}  // namespace sinew

namespace sinew {
namespace {

TEST(GaitVerdict, SaysWhenNothingWalksAndWhatTheSearchTried) {
  GaitVerdictInputs in;
  in.target_speed = 0.0186;
  in.speed = 0.0012;  // 6% of the target
  in.discovery_evaluations = 37;
  in.discovery_origin = "seed: travelling wave, amplitude 100%";
  in.discovery_speed = 0.0009;
  const std::string v = gait_verdict(in);
  EXPECT_EQ(v.rfind("no gait found", 0), 0u) << v;
  EXPECT_NE(v.find("1.2 mm/s"), std::string::npos) << v;
  EXPECT_NE(v.find("18.6 mm/s"), std::string::npos) << v;
  EXPECT_NE(v.find("37 candidate"), std::string::npos) << v;
  EXPECT_NE(v.find("travelling wave"), std::string::npos) << v;
  // measured on new designs: a slower target makes discovery settle for standing still, so it is not advice
  EXPECT_NE(v.find("A slower target does not"), std::string::npos) << v;
}

TEST(GaitVerdict, WalksAndTurnsAgainstTheTarget) {
  GaitVerdictInputs in;
  in.target_speed = 0.0142;
  in.speed = 0.0138;
  EXPECT_EQ(gait_verdict(in), "walks at 13.8 mm/s, 97% of the target's 14.2 mm/s");
  in.target_heading_change_deg = -90;
  in.heading_change_deg = -80;
  EXPECT_NE(gait_verdict(in).find("turns -80 of the target's -90 degrees (within 15)"), std::string::npos);
  in.heading_change_deg = -60;
  EXPECT_NE(gait_verdict(in).find("(more than 15 off)"), std::string::npos);
}

// controls evaluated as given (optimize --iterations 0: the flat walk on the incline) are
// described, not judged: no "no gait found" and no advice about the motors
TEST(GaitVerdict, EvaluatedControlsAreDescribedNotJudged) {
  GaitVerdictInputs in;
  in.target_speed = 0.0186;
  in.speed = 0.0045;  // 24%: below the no-gait line
  in.optimized = false;
  const std::string v = gait_verdict(in);
  EXPECT_EQ(v, "these controls (evaluated, not optimized) move the robot 4.5 mm/s along the target path, 24% of its 18.6 mm/s") << v;
  in.optimized = true;
  EXPECT_EQ(gait_verdict(in).rfind("no gait found", 0), 0u);
}

// a fall, a lunge and a slide are named in words with their figures (issue 27): a fall first,
// whatever the COM did; a gait within its tilt bound, kept up and lifting its feet, gets none
TEST(GaitVerdict, NamesAFallALungeAndASlide) {
  GaitVerdictInputs in;
  in.target_speed = 0.0142;
  in.speed = 0.0138;
  in.max_tilt_deg = 12;
  in.tilt_bound_deg = 30;
  in.speed_cycles_12 = 4.1;
  in.speed_cycles_34 = 3.9;
  in.foot_lift = 0.004;
  EXPECT_EQ(gait_verdict(in), "walks at 13.8 mm/s, 97% of the target's 14.2 mm/s");
  in.max_tilt_deg = 47;
  std::string v = gait_verdict(in);
  EXPECT_EQ(v.rfind("falls over (it tilts up to 47 degrees from upright, beyond the gait's 30): walks at 13.8", 0), 0u) << v;
  in.max_tilt_deg = 12;
  in.speed_cycles_34 = 0.4;
  v = gait_verdict(in);
  EXPECT_NE(v.find("it lunges rather than walks: 4.10 body lengths per minute over cycles 1-2, 0.40 over cycles 3-4"),
            std::string::npos) << v;
  in.speed_cycles_34 = 3.9;
  in.foot_lift = 0.0004;
  v = gait_verdict(in);
  EXPECT_NE(v.find("it slides: no foot lifts more than 1 mm (at most 0.40 mm)"), std::string::npos) << v;
  in.foot_lift = 0.004;
  in.paced_by_discovery = true;
  EXPECT_NE(gait_verdict(in).find("Gauss-Newton tracked the path's pace"), std::string::npos);
  in.kept_discovery = true;
  v = gait_verdict(in);
  EXPECT_NE(v.find("so discovery's were kept"), std::string::npos) << v;
  EXPECT_EQ(v.find("tracked the path's pace"), std::string::npos) << "one of the two is said";
  // a design that falls and finds nothing: both said
  in.speed = 0.0005;
  in.max_tilt_deg = 80;
  v = gait_verdict(in);
  EXPECT_EQ(v.rfind("falls over (it tilts up to 80 degrees", 0), 0u) << v;
  EXPECT_NE(v.find("no gait found"), std::string::npos) << v;
}

}  // namespace
}  // namespace sinew
