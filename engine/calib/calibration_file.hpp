#pragma once
// The calibration result file, CAL.json ("format": "sinew-calibration"), written by
// `calibrate` and by a sweep's calibrate tasks and read by the sweep's table: the fitted
// parameters (in the order they were fitted, by name), the marker errors before and after,
// the iterations, the alignment and the error over time. calibration_to_json writes a
// report as this record.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calib/calibrate.hpp"
#include "common/json_archive.hpp"
#include "common/result.hpp"

namespace sinew {

inline constexpr int kCalibrationFileVersion = 1;

// a number stored as null when there is none (a standard error the data do not determine)
struct NumberOrNull {
  std::optional<double> value;
  bool operator==(const NumberOrNull&) const = default;
};
void archive_read(const Json& j, const std::string& path, NumberOrNull& out);
Json archive_write(const NumberOrNull& n);

// one entry of "parameters"; its name is its key
struct CalibratedParameter {
  std::string name;
  double value = 0, initial = 0;
  NumberOrNull std_error;
  std::string field, unit;  // the robot-file field it sets, and its unit
  bool identifiable = true;
  std::string note;  // why not identifiable, or that it sits on a bound
  bool operator==(const CalibratedParameter&) const = default;
};

// "parameters": an object keyed by name that keeps the order of the fit (which the
// iterations' "values" follow), so it archives itself rather than as a sorted map
struct CalibratedParameters {
  std::vector<CalibratedParameter> list;
  const CalibratedParameter* find(const std::string& name) const;
  bool operator==(const CalibratedParameters&) const = default;
};
void archive_read(const Json& j, const std::string& path, CalibratedParameters& out);
Json archive_write(const CalibratedParameters& p);

// p_robot = rotation * p_track + translation
struct AlignmentRecord {
  // by rows: [[r00, r01, r02], [r10, ...], ...]
  std::array<Eigen::Vector3d, 3> rotation{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)};
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rms_m = 0;
  bool operator==(const AlignmentRecord&) const = default;
};

// the marker error per compared frame, before and after: for the plot
struct ErrorOverTime {
  std::vector<double> t, rms_before_m, rms_after_m;
  bool operator==(const ErrorOverTime&) const = default;
};

struct CalibrationFile {
  std::string robot, tracking;  // the files as the caller named them
  CalibratedParameters parameters;
  double rms_error_before_m = 0, rms_error_after_m = 0;
  int observations = 0;  // (frame, marker) pairs compared
  std::vector<MarkerError> markers;
  std::vector<CalibrationIteration> iterations;
  int settle_steps = 0;
  double time_offset_s = 0;
  std::optional<AlignmentRecord> alignment;  // with --align rigid
  std::string stop_reason;
  std::vector<std::string> warnings;
  bool cancelled = false;
  double seconds = 0;
  ErrorOverTime error_over_time;
  bool operator==(const CalibrationFile&) const = default;
};

template <class V, FieldsOf<CalibratedParameter> T>
void visit_fields(V& v, T& p) {
  v(Field("value").about("the fitted value, in the robot file's unit"), p.value);
  v(Field("initial").about("the robot file's value the fit started from"), p.initial);
  v(Field("std_error").about("from sigma^2 (J^T J)^-1; null when not identifiable"), p.std_error);
  v(Field("field").about("the robot-file field it sets"), p.field);
  v(Field("unit"), p.unit);
  v(Field("identifiable").about("false: the data do not determine it"), p.identifiable);
  v(Field("note").omit_default(), p.note);
}
template <class V, FieldsOf<AlignmentRecord> T>
void visit_fields(V& v, T& a) {
  v(Field("rotation").shaped("3 rows of 3 numbers"), a.rotation);
  v(Field("translation").in("m").shaped("[x, y, z] in metres"), a.translation);
  v(Field("rms_m").in("m").about("the residual of the rigid fit").ge(0), a.rms_m);
}
template <class V, FieldsOf<ErrorOverTime> T>
void visit_fields(V& v, T& e) {
  v(Field("t").in("s"), e.t);
  v(Field("rms_before_m").in("m").ge(0), e.rms_before_m);
  v(Field("rms_after_m").in("m").ge(0), e.rms_after_m);
}
template <class V, FieldsOf<CalibrationFile> T>
void visit_fields(V& v, T& f) {
  v(Field("robot").about("the robot file, as the caller named it"), f.robot);
  v(Field("tracking").about("the tracking file, as the caller named it"), f.tracking);
  v(Field("parameters").required(), f.parameters);
  v(Field("rms_error_before_m").in("m").ge(0), f.rms_error_before_m);
  v(Field("rms_error_after_m").in("m").ge(0), f.rms_error_after_m);
  v(Field("observations").about("(frame, marker) pairs compared").ge(0), f.observations);
  v(Field("markers"), f.markers);
  v(Field("iterations"), f.iterations);
  v(Field("settle_steps").ge(0), f.settle_steps);
  v(Field("time_offset_s").in("s").about("tracking time t is simulation time t - time_offset_s"), f.time_offset_s);
  v(Field("alignment").about("the tracking frame's rigid map to the robot's, with --align rigid"), f.alignment);
  v(Field("stop_reason"), f.stop_reason);
  v(Field("warnings"), f.warnings);
  v(Field("cancelled"), f.cancelled);
  v(Field("seconds").in("s").ge(0), f.seconds);
  v(Field("error_over_time"), f.error_over_time);
}

// the report as the file stores it
CalibrationFile calibration_record(const CalibrationReport& report, const std::string& robot_path,
                                   const std::string& tracking_path);
// format and version, then the fields
std::string calibration_file_to_json(const CalibrationFile& file);
// strict: the file names its format, and every key is known and of its type and range
Result<CalibrationFile> parse_calibration_json(const std::string& text, const std::string& source);
Result<CalibrationFile> load_calibration_result(const std::string& path);

// a report as the file's self-describing JSON (format "sinew-calibration")
std::string calibration_to_json(const CalibrationReport& report, const std::string& robot_path,
                                const std::string& tracking_path);

}  // namespace sinew
