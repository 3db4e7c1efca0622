// The sweep's table reads each done task's result file by the reader of its kind: an
// optimize result (io/result_io.hpp), a simulate task's summary, a calibration file. A
// result file that its reader refuses leaves the task's figures empty.
#include "sweep/collect.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "calib/calibration_file.hpp"
#include "common/atomic_file.hpp"
#include "io/result_io.hpp"
#include "sweep/task_summary.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;

// a folder of two tasks of `kind`, both done, without running anything
class CollectTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    dir_ = fs::temp_directory_path() / ("sinew_collect_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  SweepFolder folder(SweepTaskKind kind) {
    SweepFolder f;
    f.dir = dir_.string();
    f.spec.task.kind = kind;
    f.spec.task.fit = "youngs_modulus,friction";
    f.parameter_paths = {"material.youngs_modulus"};
    f.points = {SweepPoint{0, {Json(20000)}}, SweepPoint{1, {Json(30000)}}};
    for (int i = 0; i < 2; ++i) {
      fs::create_directories(f.task_dir(i));
      TaskStatus s;
      s.state = TaskState::kDone;
      s.seconds = 1.5 + i;
      EXPECT_TRUE(write_task_status(f, i, s).ok());
    }
    return f;
  }
  // task 1's result is not its kind's file: its figures stay empty
  static void write_unreadable(const SweepFolder& f) { EXPECT_TRUE(write_file_atomic(f.result_file(1), "{\"objective\": 1}").ok()); }
  fs::path dir_;
};

std::string row(const SweepTable& t, int i) {
  std::string s;
  for (int c = 0; c < sweep_column_count(t); ++c) {
    if (c) s += ',';  // cell by cell (GCC 12 warns falsely about "," + std::string, -Wrestrict)
    s += sweep_cell_text(t, t.rows[static_cast<size_t>(i)], c);
  }
  return s;
}

TEST_F(CollectTest, AnOptimizeTaskGivesItsResultFilesFigures) {
  const SweepFolder f = folder(SweepTaskKind::kOptimize);
  ResultRecord r;
  r.dt = 0.033;
  r.motor_names = {"m0"};
  r.controls = Eigen::MatrixXd::Constant(3, 1, 0.001);
  r.controls_post = r.controls;
  r.speed_body_lengths_per_min = 6.5;
  r.objective = 0.25;
  r.heading_change_deg = -2;
  r.speed_cycles_3_4 = 7;
  r.max_tilt_deg = 4.5;
  ASSERT_TRUE(save_result(f.result_file(0), r).ok());
  write_unreadable(f);
  const SweepTable t = collect_sweep(f);
  EXPECT_EQ(t.figure_names, sweep_figure_names());
  EXPECT_EQ(row(t, 0), "0,20000,done,6.5,0.25,-2,7,4.5,1.5,");
  EXPECT_EQ(row(t, 1), "1,30000,done,,,,,,2.5,");
}

TEST_F(CollectTest, ASimulateTaskGivesItsSpeed) {
  const SweepFolder f = folder(SweepTaskKind::kSimulate);
  SimulationSummary s;
  s.steps = 10;
  s.complete = true;
  s.speed_body_lengths_per_min = 0.75;
  ASSERT_TRUE(save_simulation_summary(f.result_file(0), s).ok());
  write_unreadable(f);
  const SweepTable t = collect_sweep(f);
  EXPECT_EQ(row(t, 0), "0,20000,done,0.75,,,,,1.5,");
  EXPECT_EQ(row(t, 1), "1,30000,done,,,,,,2.5,");
}

TEST_F(CollectTest, ACalibrateTaskGivesItsErrorsAndEachFittedValueWithItsStandardError) {
  const SweepFolder f = folder(SweepTaskKind::kCalibrate);
  CalibrationReport rep;
  ParameterFit e;
  e.name = "youngs_modulus";
  e.value = 31000;
  e.std_error = 120;
  ParameterFit mu;
  mu.name = "friction";
  mu.value = 2000;
  mu.std_error = std::nan("");  // not identifiable: stored as null, an empty cell
  mu.identifiable = false;
  rep.parameters = {e, mu};
  rep.rms_error_before_m = 0.004;
  rep.rms_error_after_m = 0.001;
  ASSERT_TRUE(write_file_atomic(f.result_file(0), calibration_to_json(rep, "robot.json", "track.csv")).ok());
  write_unreadable(f);
  const SweepTable t = collect_sweep(f);
  EXPECT_EQ(t.figure_names, (std::vector<std::string>{"rms_error_before_m", "rms_error_after_m", "youngs_modulus",
                                                      "youngs_modulus_std_error", "friction", "friction_std_error",
                                                      "seconds"}));
  EXPECT_EQ(row(t, 0), "0,20000,done,0.004,0.001,31000,120,2000,,1.5,");
  EXPECT_EQ(row(t, 1), "1,30000,done,,,,,,,2.5,");
}

}  // namespace
}  // namespace sinew
