// The calibration result file (calib/calibration_file.hpp) through its field lists and the
// JSON archive, and the report written as it.
#include "calib/calibration_file.hpp"

#include <cmath>

#include "common/atomic_file.hpp"

namespace sinew {

namespace {
constexpr const char* kFormat = "sinew-calibration";
}  // namespace

void archive_read(const Json& j, const std::string& path, NumberOrNull& out) {
  if (j.is_null()) out.value.reset();
  else out.value = json_double(j, path);
}

Json archive_write(const NumberOrNull& n) { return n.value ? Json(*n.value) : Json(nullptr); }

const CalibratedParameter* CalibratedParameters::find(const std::string& name) const {
  for (const CalibratedParameter& p : list)
    if (p.name == name) return &p;
  return nullptr;
}

void archive_read(const Json& j, const std::string& path, CalibratedParameters& out) {
  out.list.clear();
  for (const auto& item : json_object(j, path).items()) {
    CalibratedParameter p;
    p.name = item.key();
    read_fields_or_throw(item.value(), json_key_path(path, item.key()), p);
    out.list.push_back(std::move(p));
  }
}

Json archive_write(const CalibratedParameters& p) {
  Json o = Json::object();
  for (const CalibratedParameter& q : p.list) o[q.name] = write_fields(q);
  return o;
}

CalibrationFile calibration_record(const CalibrationReport& rep, const std::string& robot_path,
                                   const std::string& tracking_path) {
  CalibrationFile f;
  f.robot = robot_path;
  f.tracking = tracking_path;
  for (const ParameterFit& p : rep.parameters) {
    CalibratedParameter q;
    q.name = p.name;
    q.value = p.value;
    q.initial = p.initial;
    if (std::isfinite(p.std_error)) q.std_error.value = p.std_error;
    q.field = p.field;
    q.unit = p.unit;
    q.identifiable = p.identifiable;
    q.note = p.note;
    f.parameters.list.push_back(std::move(q));
  }
  f.rms_error_before_m = rep.rms_error_before_m;
  f.rms_error_after_m = rep.rms_error_after_m;
  f.observations = rep.observations;
  f.markers = rep.markers;
  f.iterations = rep.iterations;
  f.settle_steps = rep.settle_steps;
  f.time_offset_s = rep.time_offset;
  if (rep.alignment) {
    AlignmentRecord a;
    for (int r = 0; r < 3; ++r) a.rotation[static_cast<size_t>(r)] = rep.alignment->rotation.row(r).transpose();
    a.translation = rep.alignment->translation;
    a.rms_m = rep.alignment->rms_m;
    f.alignment = a;
  }
  f.stop_reason = rep.stop_reason;
  f.warnings = rep.warnings;
  f.cancelled = rep.cancelled;
  f.seconds = rep.seconds;
  f.error_over_time = {rep.frame_times, rep.frame_rms_before_m, rep.frame_rms_after_m};
  return f;
}

std::string calibration_file_to_json(const CalibrationFile& file) {
  Json j = {{"format", kFormat}, {"version", kCalibrationFileVersion}};
  j.update(write_fields(file));
  return j.dump(2) + "\n";
}

std::string calibration_to_json(const CalibrationReport& report, const std::string& robot_path,
                                const std::string& tracking_path) {
  return calibration_file_to_json(calibration_record(report, robot_path, tracking_path));
}

Result<CalibrationFile> parse_calibration_json(const std::string& text, const std::string& source) {
  Result<Json> j = parse_json_text(text, "the calibration file");
  if (!j) return Error::invalid(source + ": " + j.error().message);
  return read_document(*j, kFormat, kCalibrationFileVersion, "a calibration file", source, CalibrationFile{});
}

Result<CalibrationFile> load_calibration_result(const std::string& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  return parse_calibration_json(*text, path);
}

}  // namespace sinew
