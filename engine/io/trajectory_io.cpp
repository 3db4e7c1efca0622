// Trajectory files <-> TrajectoryRecord, through the JSON archive and the field lists of
// io/trajectory_io.hpp. The archive reads each field; this file adds the header ("format",
// "version", "steps") and what relates the arrays to each other.
#include "io/trajectory_io.hpp"

#include <filesystem>
#include <utility>

#include "common/atomic_file.hpp"
#include "common/json_archive.hpp"
#include "io/json_text.hpp"

namespace sinew {

namespace {

constexpr const char* kTrajectoryFormat = "sinew-trajectory";
constexpr const char* kTrajectoryShape = "a trajectory file is written by 'sinew --headless simulate'";

// "has 3 entries": built by appending (GCC 12 warns, wrongly, on "literal" + temporary)
std::string has(size_t n, const char* one, const char* many) {
  std::string s = "has ";
  s += std::to_string(n);
  s += n == 1 ? one : many;
  return s;
}

TrajectoryRecord read_root(const Json& j) {
  check_file_format(j, kTrajectoryFormat, kTrajectoryFileVersion, "a trajectory written by 'sinew --headless simulate'");
  // check_file_format lets a file without a version pass; every trajectory Sinew wrote has one
  if (!j.contains("version")) archive_fail("version", "missing (expected \"version\": 1)");
  if (const int version = json_int(j.at("version"), "version"); version < 1)
    archive_fail("version", std::string("must be >= 1, got ") + std::to_string(version));
  if (!j.contains("steps")) archive_fail("steps", "missing (the number of steps the file holds)");
  const int steps = json_int(j.at("steps"), "steps");
  if (steps < 0) archive_fail("steps", std::string("must be >= 0, got ") + std::to_string(steps));

  TrajectoryRecord r;
  r.requested_steps = -1;  // stays -1 when the file has none (the field is >= 0)
  read_fields_or_throw(j, "", r, {"format", "version", "steps"});
  if (r.requested_steps < 0) r.requested_steps = steps;

  // the arrays must agree with steps and nodes, or the file was cut or edited
  const auto count = [&](const char* key, size_t got, size_t expected) {
    if (got != expected)
      archive_fail(key, has(got, " entry", " entries") + " but steps = " + std::to_string(steps) + " needs " +
                            std::to_string(expected) + "; the file is damaged, re-run the simulation");
  };
  const size_t k = static_cast<size_t>(steps);
  count("states", r.states.size(), k + 1);
  count("com", r.com.size(), k + 1);
  count("reports", r.reports.size(), k);
  const Eigen::Index per_state = 3 * static_cast<Eigen::Index>(r.nodes);
  for (size_t i = 0; i < r.states.size(); ++i)
    if (r.states[i].size() != per_state)
      archive_fail(json_index_path("states", i), has(static_cast<size_t>(r.states[i].size()), " number", " numbers") +
                                                     ", expected 3 * nodes = " + std::to_string(per_state));
  return r;
}

}  // namespace

std::optional<StepStatus> step_status_from_string(const std::string& name) {
  for (const EnumWord<StepStatus>& w : enum_words(StepStatus{}))
    if (name == w.word) return w.value;
  return std::nullopt;
}

TrajectoryRecord make_trajectory_record(const Model& model, const Trajectory& trajectory, const std::string& robot_path,
                                        int requested_steps) {
  TrajectoryRecord r;
  r.robot = robot_path;
  r.robot_name = model.name;
  r.dt = model.time_step;
  r.nodes = model.num_nodes();
  r.complete = trajectory.ok();
  r.requested_steps = requested_steps >= 0 ? requested_steps : static_cast<int>(trajectory.controls.rows());
  r.states = trajectory.states;
  r.reports = trajectory.reports;
  r.com.reserve(r.states.size());
  for (const Eigen::VectorXd& x : r.states) r.com.push_back(center_of_mass(model, x));
  return r;
}

std::string trajectory_to_json(const TrajectoryRecord& r) {
  Json j;
  j["format"] = kTrajectoryFormat;
  j["version"] = kTrajectoryFileVersion;
  Json fields = write_fields(r);
  for (auto& item : fields.items()) {
    j[item.key()] = std::move(item.value());
    if (item.key() == "dt") j["steps"] = r.steps();  // where version 1 files have always had it
  }
  return json_with_records_on_lines(j);
}

Result<TrajectoryRecord> parse_trajectory_json(const std::string& text, const std::string& source) {
  Result<Json> j = parse_file_json(text, source, kTrajectoryShape);
  if (!j) return j.error();
  if (!j->is_object())
    return Error::invalid(source + ": expected a JSON object, got " + j->type_name() + "; " + kTrajectoryShape);
  try {
    return read_root(*j);
  } catch (const ArchiveFailure& f) {
    return Error::invalid(source + ": " + f.message);
  } catch (const Json::exception& e) {  // should not happen: the archive checks every access first
    return Error{ErrorCode::kInternal, source + ": reading the trajectory: " + e.what()};
  }
}

Status save_trajectory(const std::string& path, const TrajectoryRecord& record) {
  return write_file_atomic(path, trajectory_to_json(record));
}

Result<TrajectoryRecord> load_trajectory(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error::io("trajectory file '" + path + "' does not exist");
  Result<std::string> text = read_file(path);
  if (!text) return Error::io("cannot read the trajectory file: " + text.error().message);
  return parse_trajectory_json(*text, path);
}

}  // namespace sinew
