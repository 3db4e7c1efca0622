// Calibration: the parameter Jacobian of whole rollouts (settling included) against finite
// differences of rollouts, recovery of known parameters from noisy synthetic tracking, and
// the errors and flat directions a user meets.
#include "calib/calibrate.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "diff/finite_difference.hpp"
#include "io/result_io.hpp"

namespace sinew {
namespace {

// a foam bar with a cable along its side, 8 markers on its surface
testing::BoxRobot marked_bar() {
  auto r = testing::make_box_robot({0.06, 0.02, 0.02}, 6, 2, 2);
  r.spec.material.damping = 500.0;  // Pa s: a relaxation time eta / E of half a time step
  r.spec.motor_mass.mass = 0.005;
  r.spec.cables[0].stiffness = 50.0;  // soft enough that the body's stiffness shapes the bend
  r.spec.simulation.newton_tolerance = 1e-10;
  const double L = 0.06, H = 0.02, W = 0.02;
  int i = 0;
  for (double fx : {0.05, 0.35, 0.65, 0.95})
    for (double z : {0.0, W}) {
      std::string name = "m";  // (not "m" + ...: GCC 12 warns falsely, -Wrestrict)
      name += std::to_string(++i);
      r.spec.markers.push_back({name, {fx * L, 0.6 * H, z}});
    }
  return r;
}

// a pull on the cable and a release, then rest: the bar bends, its feet slide, it rings down
Eigen::MatrixXd pull_and_release(int steps) {
  Eigen::MatrixXd u(steps, 1);
  for (int k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    u(k, 0) = t < 0.4 ? 0.015 * std::sin(M_PI * t / 0.4) : 0.0;
  }
  return u;
}

std::vector<std::string> names_of(const std::vector<MarkerSpec>& markers) {
  std::vector<std::string> n;
  for (const auto& m : markers) n.push_back(m.name);
  return n;
}

// quick pulls and slow releases: the bar inches along the ground, so friction shows
Eigen::MatrixXd inching(int steps, int period) {
  Eigen::MatrixXd u(steps, 1);
  for (int k = 0; k < steps; ++k) {
    const double phase = static_cast<double>(k % period) / period;
    u(k, 0) = phase < 0.25 ? 0.02 * phase / 0.25 : 0.02 * (1 - phase) / 0.75;
  }
  return u;
}

TEST(Calibrate, ParameterJacobianOfRolloutsMatchesFiniteDifferences) {
  auto r = marked_bar();
  const Eigen::MatrixXd u = pull_and_release(16);
  for (FrictionModel law : {FrictionModel::kPaper, FrictionModel::kCoulomb}) {
    r.spec.ground.friction_model = law;
    r.spec.ground.coulomb_slip_speed = 1e-3;
    const std::vector<ModelParameter> wrt = all_parameters();
    auto mt = marker_trajectory(r.spec, r.mesh, u, wrt);
    ASSERT_TRUE(mt) << mt.error().message;
    const int K = static_cast<int>(u.rows());
    ASSERT_EQ(static_cast<int>(mt->jacobian.size()), K + 1);
    for (size_t j = 0; j < wrt.size(); ++j) {
      const double v = parameter_value(r.spec, wrt[j]), h = 1e-4;
      auto plus = marker_trajectory(with_parameter(r.spec, wrt[j], v * std::exp(h)), r.mesh, u, {});
      auto minus = marker_trajectory(with_parameter(r.spec, wrt[j], v * std::exp(-h)), r.mesh, u, {});
      ASSERT_TRUE(plus && minus);
      ASSERT_EQ(plus->settle_steps, mt->settle_steps) << parameter_name(wrt[j]);
      ASSERT_EQ(minus->settle_steps, mt->settle_steps) << parameter_name(wrt[j]);
      Eigen::MatrixXd analytic(K + 1, mt->markers.cols()), fd(K + 1, mt->markers.cols());
      for (int k = 0; k <= K; ++k) {
        analytic.row(k) = mt->jacobian[k].col(static_cast<Eigen::Index>(j)).transpose();
        fd.row(k) = (plus->markers.row(k) - minus->markers.row(k)) / (2 * h);
      }
      EXPECT_LT(relative_error(analytic, fd, 1e-9), 2e-4)
          << (law == FrictionModel::kPaper ? "paper" : "coulomb") << " friction, d markers / d log "
          << parameter_name(wrt[j]) << ": |analytic| " << analytic.norm() << ", |fd| " << fd.norm();
    }
  }
}

// a quick check of the fit on the bar: modulus and damping from 0.2 mm noise, a factor of 2 off
// (the bar slides too little to tell its friction; the Puppy's walk below does)
TEST(Calibrate, RecoversModulusAndDampingOfABar) {
  auto truth = marked_bar();
  truth.spec.material.youngs_modulus = 3.0e4;
  truth.spec.ground.friction = 50.0;
  truth.spec.material.damping = 500.0;
  const Eigen::MatrixXd u = inching(48, 12);
  auto sim = simulate_markers(truth.spec, truth.mesh, u);
  ASSERT_TRUE(sim) << sim.error().message;
  const TrackingData track = synthetic_tracking(*sim, names_of(truth.spec.markers), truth.spec.simulation.time_step, 0.2e-3, 7);

  RobotSpec start = truth.spec;
  start.material.youngs_modulus = 6.0e4;
  start.material.damping = 1000.0;
  CalibrationOptions opt;
  opt.fit = {ModelParameter::kYoungsModulus, ModelParameter::kDamping};
  auto rep = calibrate(start, truth.mesh, u, track, opt);
  ASSERT_TRUE(rep) << rep.error().message;
  ASSERT_EQ(rep->parameters.size(), 2u);
  for (const auto& p : rep->parameters) std::printf("%s: %.6g (initial %.6g, +- %.3g)\n", p.name.c_str(), p.value, p.initial, p.std_error);
  std::printf("rms %.3f mm -> %.3f mm in %zu iterations (%s), %.1f s\n", rep->rms_error_before_m * 1e3,
              rep->rms_error_after_m * 1e3, rep->iterations.size() - 1, rep->stop_reason.c_str(), rep->seconds);
  EXPECT_NEAR(rep->parameters[0].value / 3.0e4, 1.0, 0.02);
  EXPECT_NEAR(rep->parameters[1].value / 500.0, 1.0, 0.10);
  // the fit's residual is the noise: sqrt(3) x 0.2 mm per 3D position
  EXPECT_NEAR(rep->rms_error_after_m, std::sqrt(3.0) * 0.2e-3, 0.05e-3);
  EXPECT_GT(rep->rms_error_before_m, 2 * rep->rms_error_after_m);
  for (const auto& p : rep->parameters) {
    EXPECT_TRUE(p.identifiable) << p.name << ": " << p.note;
    EXPECT_GT(p.std_error, 0) << p.name;
  }
  // apply writes exactly the fitted fields
  const RobotSpec applied = apply_calibration(start, *rep);
  EXPECT_DOUBLE_EQ(applied.material.youngs_modulus, rep->parameters[0].value);
  EXPECT_DOUBLE_EQ(applied.material.density, start.material.density);
}

// the Puppy's own walk over its prep phase and the first half cycle (a short horizon of the
// benchmark's full 168 steps), Coulomb-free: the paper's friction law
TEST(Calibrate, RecoversThePuppysParametersFromItsWalk) {
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/puppy.json");
  ASSERT_TRUE(spec) << spec.error().message;
  auto mesh = load_body_mesh(*spec);
  ASSERT_TRUE(mesh);
  auto result = load_result(std::string(SINEW_SOURCE_DIR) + "/robots/puppy_walk_result.json");
  ASSERT_TRUE(result) << result.error().message;
  const Eigen::MatrixXd u = result->controls.topRows(60);
  RobotSpec truth = *spec;
  truth.markers = spread_markers(*mesh);
  truth.material.damping = 300.0;
  auto sim = simulate_markers(truth, *mesh, u);
  ASSERT_TRUE(sim) << sim.error().message;
  const TrackingData track = synthetic_tracking(*sim, names_of(truth.markers), truth.simulation.time_step, 0.5e-3, 11);
  RobotSpec start = truth;
  start.material.youngs_modulus *= 2;
  start.ground.friction /= 2;
  start.material.damping *= 2;
  CalibrationOptions opt;
  opt.fit = {ModelParameter::kYoungsModulus, ModelParameter::kFriction, ModelParameter::kDamping};
  auto rep = calibrate(start, *mesh, u, track, opt);
  ASSERT_TRUE(rep) << rep.error().message;
  for (const auto& p : rep->parameters) std::printf("%s: %.6g (initial %.6g, +- %.3g)\n", p.name.c_str(), p.value, p.initial, p.std_error);
  std::printf("rms %.3f mm -> %.3f mm in %zu iterations (%s), %.1f s\n", rep->rms_error_before_m * 1e3,
              rep->rms_error_after_m * 1e3, rep->iterations.size() - 1, rep->stop_reason.c_str(), rep->seconds);
  EXPECT_NEAR(rep->parameters[0].value / truth.material.youngs_modulus, 1.0, 0.02);
  EXPECT_NEAR(rep->parameters[1].value / truth.ground.friction, 1.0, 0.05);
  EXPECT_NEAR(rep->parameters[2].value / truth.material.damping, 1.0, 0.10);
}

TEST(Calibrate, MismatchedMarkerNamesAreNamed) {
  auto r = marked_bar();
  const Eigen::MatrixXd u = pull_and_release(8);
  auto sim = simulate_markers(r.spec, r.mesh, u);
  ASSERT_TRUE(sim);
  std::vector<MarkerSpec> other = r.spec.markers;
  for (auto& m : other) m.name = "tracker_" + m.name;
  const TrackingData track = synthetic_tracking(*sim, names_of(other), r.spec.simulation.time_step, 0, 1);
  CalibrationOptions opt;
  opt.fit = {ModelParameter::kYoungsModulus};
  auto rep = calibrate(r.spec, r.mesh, u, track, opt);
  ASSERT_FALSE(rep);
  EXPECT_NE(rep.error().message.find("m1"), std::string::npos) << rep.error().message;
  EXPECT_NE(rep.error().message.find("tracker_m1"), std::string::npos) << rep.error().message;
  // one marker renamed: compared without it, and told
  std::vector<MarkerSpec> one = r.spec.markers;
  one[0].name = "stray";
  auto rep2 = calibrate(r.spec, r.mesh, u, synthetic_tracking(*sim, names_of(one), r.spec.simulation.time_step, 0, 1), opt);
  ASSERT_TRUE(rep2) << rep2.error().message;
  ASSERT_FALSE(rep2->warnings.empty());
  EXPECT_NE(rep2->warnings[0].find("m1"), std::string::npos) << rep2->warnings[0];
}

// nothing pulls the cables: their stiffness does not move a marker, and the fit says so
TEST(Calibrate, AFlatDirectionIsReportedNotANumber) {
  auto r = marked_bar();
  const Eigen::MatrixXd still = Eigen::MatrixXd::Zero(10, 1);
  auto sim = simulate_markers(r.spec, r.mesh, still);
  ASSERT_TRUE(sim);
  const TrackingData track = synthetic_tracking(*sim, names_of(r.spec.markers), r.spec.simulation.time_step, 1e-4, 3);
  CalibrationOptions opt;
  opt.fit = {ModelParameter::kYoungsModulus, ModelParameter::kCableStiffness};
  opt.max_iterations = 3;
  auto rep = calibrate(r.spec, r.mesh, still, track, opt);
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_TRUE(rep->parameters[0].identifiable) << rep->parameters[0].note;  // the sag under gravity tells the modulus
  EXPECT_FALSE(rep->parameters[1].identifiable);
  EXPECT_NE(rep->parameters[1].note.find("not identifiable"), std::string::npos);
  EXPECT_TRUE(std::isnan(rep->parameters[1].std_error));
}

TEST(Calibrate, RigidAlignmentUndoesACameraFrame) {
  auto r = marked_bar();
  const Eigen::MatrixXd u = pull_and_release(12);
  auto sim = simulate_markers(r.spec, r.mesh, u);
  ASSERT_TRUE(sim);
  TrackingData track = synthetic_tracking(*sim, names_of(r.spec.markers), r.spec.simulation.time_step, 0, 1);
  // the camera's frame: rotated 30 degrees about y and 10 about x, shifted
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.52, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Eigen::Vector3d t(0.5, -0.2, 1.0);
  for (Eigen::Index f = 0; f < track.positions.rows(); ++f)
    for (Eigen::Index m = 0; m < track.positions.cols() / 3; ++m)
      track.positions.block<1, 3>(f, 3 * m) = (R * track.positions.block<1, 3>(f, 3 * m).transpose() + t).transpose();
  CalibrationOptions opt;
  opt.fit = {ModelParameter::kYoungsModulus};
  opt.max_iterations = 2;
  auto plain = calibrate(r.spec, r.mesh, u, track, opt);
  ASSERT_TRUE(plain);
  EXPECT_GT(plain->rms_error_before_m, 0.1);
  opt.align_rigid = true;
  auto aligned = calibrate(r.spec, r.mesh, u, track, opt);
  ASSERT_TRUE(aligned) << aligned.error().message;
  ASSERT_TRUE(aligned->alignment);
  EXPECT_LT(aligned->rms_error_before_m, 1e-6);
  EXPECT_LT((aligned->alignment->rotation - R.transpose()).norm(), 1e-6);
}

TEST(Calibrate, BadRequestsGetClearErrors) {
  auto r = marked_bar();
  const Eigen::MatrixXd u = pull_and_release(8);
  EXPECT_FALSE(parse_parameter_list("youngs_modulus,stiffness"));
  EXPECT_NE(parse_parameter_list("youngs_modulus,stiffness").error().message.find("stiffness"), std::string::npos);
  auto ok = parse_parameter_list("youngs_modulus, friction");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->size(), 2u);
  TrackingData late;
  late.markers = {"m1"};
  late.times = {10.0, 10.1};
  late.positions = Eigen::MatrixXd::Zero(2, 3);
  CalibrationOptions opt;
  opt.fit = {ModelParameter::kYoungsModulus};
  auto rep = calibrate(r.spec, r.mesh, u, late, opt);
  ASSERT_FALSE(rep);
  EXPECT_NE(rep.error().message.find("--time-offset"), std::string::npos) << rep.error().message;
  RobotSpec no_damping = r.spec;
  no_damping.material.damping = 0;
  opt.fit = {ModelParameter::kDamping};
  auto sim = simulate_markers(r.spec, r.mesh, u);
  ASSERT_TRUE(sim);
  auto zero = calibrate(no_damping, r.mesh, u, synthetic_tracking(*sim, names_of(r.spec.markers), 0.033, 0, 1), opt);
  ASSERT_FALSE(zero);
  EXPECT_NE(zero.error().message.find("positive starting value"), std::string::npos);
}

}  // namespace
}  // namespace sinew
