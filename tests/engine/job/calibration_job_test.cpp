// The background calibration job (job/calibration_job.hpp): incomplete requests are
// refused before a thread starts, a run publishes a snapshot an iteration and ends
// finished with the report, and Cancel stops it with what it had.
#include "job/calibration_job.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "mesh/mesh_io.hpp"
#include "model/compile.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

using Clock = std::chrono::steady_clock;

struct Tripod {
  RobotSpec spec;
  std::shared_ptr<const TetMesh> mesh;
  Eigen::MatrixXd controls;
  std::shared_ptr<const TrackingData> tracking;
};

// the Tripod with eight markers, 12 steps of a contraction ramp, and tracking of the same
// controls played by a 20% stiffer foam
Tripod tripod() {
  Tripod t;
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
  EXPECT_TRUE(spec.ok());
  t.spec = *spec;
  auto mesh = load_body_mesh(t.spec);
  EXPECT_TRUE(mesh.ok());
  t.mesh = std::make_shared<const TetMesh>(*mesh);
  t.spec.markers = spread_markers(*t.mesh);
  t.controls = Eigen::MatrixXd::Zero(12, static_cast<Eigen::Index>(t.spec.motors.size()));
  for (Eigen::Index k = 0; k < t.controls.rows(); ++k) t.controls.row(k).setConstant(0.001 * static_cast<double>(k));
  RobotSpec real = t.spec;
  real.material.youngs_modulus *= 1.2;
  auto markers = simulate_markers(real, *t.mesh, t.controls);
  EXPECT_TRUE(markers.ok()) << (markers.ok() ? "" : markers.error().message);
  std::vector<std::string> names;
  for (const auto& m : t.spec.markers) names.push_back(m.name);
  t.tracking = std::make_shared<const TrackingData>(synthetic_tracking(*markers, names, t.spec.simulation.time_step, 1e-4, 3));
  return t;
}

std::shared_ptr<const CalibrationSnapshot> wait(const CalibrationJob& job, double seconds = 300) {
  const auto t0 = Clock::now();
  while (job.busy() && std::chrono::duration<double>(Clock::now() - t0).count() < seconds)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return job.snapshot();
}

TEST(CalibrationJob, IncompleteRequestsAreRefusedBeforeAnyWork) {
  CalibrationJob job;
  CalibrationRequest r;
  EXPECT_FALSE(job.start(r).ok());  // no mesh
  const Tripod t = tripod();
  r.mesh = t.mesh;
  r.spec = t.spec;
  auto st = job.start(r);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("tracking"), std::string::npos) << st.error().message;
  r.tracking = t.tracking;
  r.options.fit.clear();
  EXPECT_FALSE(job.start(r).ok());
  EXPECT_FALSE(job.busy());
  EXPECT_EQ(job.snapshot()->state, JobState::kIdle);
}

TEST(CalibrationJob, PublishesEveryIterationAndFinishesWithTheReport) {
  const Tripod t = tripod();
  CalibrationJob job;
  CalibrationRequest r;
  r.spec = t.spec;
  r.mesh = t.mesh;
  r.controls = t.controls;
  r.tracking = t.tracking;
  r.options.fit = {ModelParameter::kYoungsModulus};
  r.options.max_iterations = 5;
  r.design_revision = 42;
  ASSERT_TRUE(job.start(r).ok());
  EXPECT_TRUE(job.busy());
  EXPECT_FALSE(job.start(r).ok()) << "one run at a time";
  auto s = wait(job);
  ASSERT_EQ(s->state, JobState::kFinished) << s->message;
  EXPECT_EQ(s->design_revision, 42u);
  ASSERT_TRUE(s->report);
  ASSERT_EQ(s->names, std::vector<std::string>{"youngs_modulus"});
  EXPECT_EQ(s->iterations.size(), s->report->iterations.size());
  EXPECT_LT(s->report->rms_error_after_m, s->report->rms_error_before_m);
  EXPECT_NEAR(s->report->parameters.at(0).value, 1.2 * t.spec.material.youngs_modulus, 0.05 * t.spec.material.youngs_modulus);
  EXPECT_EQ(t.spec.material.youngs_modulus, r.spec.material.youngs_modulus) << "the request's design is a copy, unchanged";
}

TEST(CalibrationJob, CancelStopsTheRun) {
  const Tripod t = tripod();
  CalibrationJob job;
  CalibrationRequest r;
  r.spec = t.spec;
  r.mesh = t.mesh;
  r.controls = t.controls;
  r.tracking = t.tracking;
  r.options.fit = {ModelParameter::kYoungsModulus, ModelParameter::kFriction};
  r.options.max_iterations = 50;
  ASSERT_TRUE(job.start(r).ok());
  job.cancel();
  auto s = wait(job, 120);
  EXPECT_FALSE(job.busy());
  EXPECT_EQ(s->state, JobState::kCancelled) << s->message;
}

}  // namespace
}  // namespace sinew
