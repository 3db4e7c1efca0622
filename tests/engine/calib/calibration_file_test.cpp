// The calibration result file: a report is written with the keys and shape it always had,
// every field round-trips, and the strict reader refuses an unknown key or a wrong type by
// its path.
#include "calib/calibration_file.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "../field_test_util.hpp"
#include "common/atomic_file.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;
using testing::expect_round_trip;

CalibrationReport small_report() {
  CalibrationReport r;
  ParameterFit e;
  e.parameter = ModelParameter::kYoungsModulus;
  e.name = "youngs_modulus";
  e.field = "material.youngs_modulus";
  e.unit = "Pa";
  e.initial = 60000;
  e.value = 30000;
  e.std_error = 150;
  ParameterFit mu;
  mu.parameter = ModelParameter::kFriction;
  mu.name = "friction";
  mu.field = "ground.friction";
  mu.unit = "1/m";
  mu.initial = 1000;
  mu.value = 2000;
  mu.std_error = std::numeric_limits<double>::quiet_NaN();
  mu.identifiable = false;
  mu.note = "not identifiable";
  r.parameters = {e, mu};  // in the order of the fit, not by name
  r.iterations = {{0, 0.5, 0.002, {60000, 1000}, 0.001, 0.1}};
  r.markers = {{"m1", 0.003, 0.001, 10}};
  r.rms_error_before_m = 0.003;
  r.rms_error_after_m = 0.001;
  r.observations = 20;
  r.settle_steps = 12;
  RigidAlignment a;
  a.rotation << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  a.translation = Eigen::Vector3d(0.1, 0.2, 0.3);
  a.rms_m = 0.0005;
  r.alignment = a;
  r.time_offset = 0.05;
  r.stop_reason = "converged";
  r.warnings = {"w"};
  r.seconds = 3.5;
  r.frame_times = {0, 0.033};
  r.frame_rms_before_m = {0.003, 0.004};
  r.frame_rms_after_m = {0.001, 0.002};
  return r;
}

// the keys, their order and the shape `calibrate` wrote before the file had a record
TEST(CalibrationFile, AReportIsWrittenWithTheKeysAndShapeItAlwaysHad) {
  const Json expected = Json::parse(R"({
    "format": "sinew-calibration", "version": 1, "robot": "r.json", "tracking": "t.csv",
    "parameters": {
      "youngs_modulus": {"value": 30000, "initial": 60000, "std_error": 150, "field": "material.youngs_modulus",
                         "unit": "Pa", "identifiable": true},
      "friction": {"value": 2000, "initial": 1000, "std_error": null, "field": "ground.friction", "unit": "1/m",
                   "identifiable": false, "note": "not identifiable"}},
    "rms_error_before_m": 0.003, "rms_error_after_m": 0.001, "observations": 20,
    "markers": [{"name": "m1", "rms_before_m": 0.003, "rms_after_m": 0.001, "observations": 10}],
    "iterations": [{"iteration": 0, "objective": 0.5, "rms_error_m": 0.002, "values": [60000, 1000], "damping": 0.001,
                    "seconds": 0.1}],
    "settle_steps": 12, "time_offset_s": 0.05,
    "alignment": {"rotation": [[0, -1, 0], [1, 0, 0], [0, 0, 1]], "translation": [0.1, 0.2, 0.3], "rms_m": 0.0005},
    "stop_reason": "converged", "warnings": ["w"], "cancelled": false, "seconds": 3.5,
    "error_over_time": {"t": [0, 0.033], "rms_before_m": [0.003, 0.004], "rms_after_m": [0.001, 0.002]}})");
  CalibrationReport r = small_report();
  EXPECT_EQ(Json::parse(calibration_to_json(r, "r.json", "t.csv")), expected);
  // no alignment without --align rigid
  r.alignment.reset();
  Json unaligned = expected;
  unaligned.erase("alignment");
  EXPECT_EQ(Json::parse(calibration_to_json(r, "r.json", "t.csv")), unaligned);
}

TEST(CalibrationFile, EveryMemberIsListedAndEveryFieldRoundTrips) {
  // a parameter's name is its key in "parameters"
  EXPECT_EQ(member_count<CalibratedParameter>(), field_count<CalibratedParameter>() + 1);
  EXPECT_EQ(member_count<AlignmentRecord>(), field_count<AlignmentRecord>());
  EXPECT_EQ(member_count<ErrorOverTime>(), field_count<ErrorOverTime>());
  EXPECT_EQ(member_count<CalibrationFile>(), field_count<CalibrationFile>());
  EXPECT_EQ(member_count<MarkerError>(), field_count<MarkerError>());
  EXPECT_EQ(member_count<CalibrationIteration>(), field_count<CalibrationIteration>());

  CalibrationFile f = calibration_record(small_report(), "r.json", "t.csv");
  f.cancelled = true;
  expect_round_trip(f);
  CalibratedParameter p = f.parameters.list[1];
  p.name.clear();  // the key, written by the map around it
  p.std_error.value = 2.5;
  expect_round_trip(p);
  expect_round_trip(*f.alignment);
  expect_round_trip(f.error_over_time);
  expect_round_trip(f.markers[0]);
  CalibrationIteration it = f.iterations[0];
  it.iteration = 2;
  expect_round_trip(it);

  // through the file, by its reader
  const fs::path path = fs::temp_directory_path() / ("sinew_calibration_file_" + std::to_string(::getpid()) + ".json");
  ASSERT_TRUE(write_file_atomic(path.string(), calibration_file_to_json(f)).ok());
  auto back = load_calibration_result(path.string());
  fs::remove(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(*back == f);
  EXPECT_EQ(back->parameters.list[0].name, "youngs_modulus");  // the order of the fit
  EXPECT_FALSE(back->parameters.find("friction")->std_error.value.has_value());
  EXPECT_FALSE(load_calibration_result(path.string()).ok());
}

TEST(CalibrationFile, UnknownKeysAndWrongTypesAreRefusedByPath) {
  const auto refused = [](const std::string& body, const std::string& message) {
    auto f = parse_calibration_json(R"({"format": "sinew-calibration", "version": 1, )" + body + "}", "cal.json");
    ASSERT_FALSE(f.ok()) << body;
    EXPECT_EQ(f.error().message, "cal.json: " + message);
  };
  refused(R"("parameters": {"youngs_modulus": {"valeu": 1}})",
          "parameters.youngs_modulus.valeu: unknown key (expected one of: value, initial, std_error, field, unit, "
          "identifiable, note)");
  refused(R"("parameters": {}, "rms_error": 1)",
          "rms_error: unknown key (expected one of: format, version, robot, tracking, parameters, rms_error_before_m, "
          "rms_error_after_m, observations, markers, iterations, settle_steps, time_offset_s, alignment, stop_reason, "
          "warnings, cancelled, seconds, error_over_time)");
  refused(R"("parameters": {"friction": {"std_error": "x"}})", "parameters.friction.std_error: expected a number, got string");
  refused(R"("parameters": [], "observations": 1)", "parameters: expected an object, got array");
  refused(R"("parameters": {}, "markers": [{"name": "m", "observations": "3"}])",
          "markers[0].observations: expected an integer, got string");
  refused(R"("parameters": {}, "alignment": {"rotation": [[1, 0, 0], [0, 1, 0]]})",
          "alignment.rotation: expected 3 rows of 3 numbers, got 2 numbers");
  refused(R"("parameters": {}, "iterations": [{"values": [1, null]}])",
          "iterations[0].values[1]: expected a number, got null");
  refused(R"("parameters": {}, "rms_error_after_m": -1)", "rms_error_after_m: must be >= 0, got -1");
  refused(R"("robot": "r.json")", "parameters: missing");
  auto other = parse_calibration_json(R"({"format": "sinew-result"})", "cal.json");
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.error().message,
            "cal.json: format: not a calibration file (expected \"format\": \"sinew-calibration\", got string \"sinew-result\")");
}

}  // namespace
}  // namespace sinew
