#include "sweep/sweep_folder.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>

#include "common/atomic_file.hpp"
#include "common/json_archive.hpp"
#include "io/result_io.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestFormat = "sinew-sweep-folder";
constexpr const char* kStatusFormat = "sinew-sweep-task-status";

// copies of input files into DIR/inputs, one per source file, named after it
class InputCopies {
 public:
  explicit InputCopies(std::string dir) : dir_(std::move(dir)) {}

  // the copy's name inside DIR (inputs/NAME) for `source` (absolute); reads it now
  Result<std::string> add(const std::string& source, const std::string& preferred_name) {
    if (auto it = by_source_.find(source); it != by_source_.end()) return it->second;
    auto bytes = read_file(source);
    if (!bytes) return bytes.error();
    std::string name = preferred_name;
    for (int k = 2; files_.count(name); ++k)
      name = fs::path(preferred_name).stem().string() + "_" + std::to_string(k) + fs::path(preferred_name).extension().string();
    files_[name] = *bytes;
    by_source_[source] = "inputs/" + name;
    return "inputs/" + name;
  }

  std::map<std::string, std::string> hashes() const {
    std::map<std::string, std::string> h;
    for (const auto& [name, bytes] : files_) h[name] = fnv1a_hex(bytes);
    return h;
  }

  Status write() const {
    std::error_code ec;
    fs::create_directories(fs::path(dir_) / "inputs", ec);
    if (ec) return Error::io("cannot create " + (fs::path(dir_) / "inputs").string() + ": " + ec.message());
    for (const auto& [name, bytes] : files_)
      if (Status st = write_file_atomic((fs::path(dir_) / "inputs" / name).string(), bytes); !st) return st;
    return ok_status();
  }

 private:
  std::string dir_;
  std::map<std::string, std::string> files_;      // name -> bytes
  std::map<std::string, std::string> by_source_;  // absolute source -> inputs/name
};

std::string absolute_from(const std::string& base_dir, const std::string& path) {
  fs::path p(path);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal().string() : c.string();
}

// the parts of a manifest that say which sweep it is (not where it was started from), as
// this build writes them: a folder made by an earlier build that wrote defaults differently
// is still the same sweep
Json identity(const SweepManifest& manifest) {
  Json id = write_fields(manifest);
  id.erase("source");
  return id;
}

std::string folder_absolute(const std::string& dir) {
  std::error_code ec;
  const fs::path a = fs::absolute(dir, ec);
  return (ec ? fs::path(dir) : a).lexically_normal().string();
}

}  // namespace

std::string SweepFolder::task_dir(int index) const {
  char name[32];
  std::snprintf(name, sizeof name, "%04d", index);
  return (fs::path(dir) / "tasks" / name).string();
}
std::string SweepFolder::robot_file(int index) const { return task_dir(index) + "/robot.json"; }
std::string SweepFolder::result_file(int index) const { return task_dir(index) + "/result.json"; }
std::string SweepFolder::status_file(int index) const { return task_dir(index) + "/status.json"; }
std::string SweepFolder::log_file(int index) const { return task_dir(index) + "/log.txt"; }
std::string SweepFolder::name() const {
  fs::path p(dir);
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

Result<SweepFolder> prepare_sweep_folder(const SweepSpec& spec, const std::string& dir_in) {
  const std::string dir = folder_absolute(dir_in);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    return Error::invalid("--out '" + dir_in + "' is a file, not a folder; choose a folder for the sweep");

  // the base robot must itself be a valid robot file
  auto base_bytes = read_file(spec.robot_path);
  if (!base_bytes) return base_bytes.error();
  if (auto base = parse_robot_json(*base_bytes); !base)
    return Error::invalid(spec.robot_path + ": " + base.error().message);
  const Json base_robot = Json::parse(*base_bytes);
  const std::string robot_dir = fs::path(spec.robot_path).parent_path().string();

  // the sweep as DIR holds it: every input a copy in DIR/inputs
  InputCopies inputs(dir);
  SweepManifest manifest;
  manifest.source = spec.source_path;
  manifest.sweep = spec;
  manifest.sweep.source_path.clear();
  const std::pair<std::string*, std::string> copies[] = {
      {&manifest.sweep.robot_path, fs::path(spec.robot_path).filename().string()},
      {&manifest.sweep.task.controls, "controls" + fs::path(spec.task.controls).extension().string()},
      {&manifest.sweep.task.tracking, "tracking" + fs::path(spec.task.tracking).extension().string()},
      {&manifest.sweep.task.warm_start, "warm_start.json"}};
  for (const auto& [file, name] : copies) {
    if (file->empty()) continue;
    auto copy = inputs.add(*file, name);
    if (!copy) return copy.error();
    *file = *copy;
  }

  // every task's robot file, judged before anything is written
  const std::vector<SweepPoint> points = expand_sweep(spec);
  std::vector<std::string> robots;
  for (const SweepPoint& pt : points) {
    auto robot = robot_for_task(spec, base_robot, pt);
    if (!robot) return robot.error();
    // the body mesh: a copy in DIR/inputs, named from the task's folder
    Json& body = (*robot)["body"];
    for (const char* key : {"tet_mesh", "surface_mesh"}) {
      if (!body.contains(key)) continue;
      const std::string source = absolute_from(robot_dir, body[key].get<std::string>());
      auto copy = inputs.add(source, fs::path(source).filename().string());
      if (!copy) return Error::invalid(spec.source_path + ": task " + std::to_string(pt.index) + ": body." + key +
                                       ": " + copy.error().message);
      body[key] = "../../" + *copy;
    }
    robots.push_back(robot->dump(2) + "\n");
  }

  for (const auto& p : spec.parameters) manifest.parameters.push_back(p.path.text);
  manifest.tasks = points;
  manifest.inputs = inputs.hashes();

  const std::string manifest_path = (fs::path(dir) / "sweep.json").string();
  if (fs::exists(manifest_path, ec)) {
    auto old = open_sweep_folder(dir);
    if (!old) return old.error();
    if (identity(old->manifest) != identity(manifest))
      return Error::invalid("--out '" + dir_in + "' holds a different sweep (its sweep.json differs: another sweep "
                            "file, other values, or the robot or its inputs changed since); choose another folder, "
                            "or remove this one to start over");
    return old;
  }
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec))
    return Error::invalid("--out '" + dir_in + "' is a folder that is not empty and holds no sweep; choose a new or "
                          "empty folder");

  fs::create_directories(dir, ec);
  if (ec) return Error::io("cannot create the folder '" + dir + "': " + ec.message());
  if (Status st = inputs.write(); !st) return st.error();
  for (size_t i = 0; i < points.size(); ++i) {
    SweepFolder tmp;
    tmp.dir = dir;
    fs::create_directories(tmp.task_dir(static_cast<int>(i)), ec);
    if (ec) return Error::io("cannot create " + tmp.task_dir(static_cast<int>(i)) + ": " + ec.message());
    if (Status st = write_file_atomic(tmp.robot_file(static_cast<int>(i)), robots[i]); !st) return st.error();
  }
  fs::create_directories(fs::path(dir) / "slurm", ec);
  // the manifest last: a folder with a manifest is complete
  Json stored = {{"format", kManifestFormat}, {"version", kSweepFolderVersion}};
  stored.update(write_fields(manifest));
  if (Status st = write_file_atomic(manifest_path, stored.dump(2) + "\n"); !st) return st.error();
  return open_sweep_folder(dir);
}

Result<SweepFolder> open_sweep_folder(const std::string& dir_in) {
  SweepFolder f;
  f.dir = folder_absolute(dir_in);
  const std::string path = (fs::path(f.dir) / "sweep.json").string();
  auto text = read_file(path);
  if (!text) return Error::invalid(dir_in + " is not a sweep folder (" + text.error().message + ")");
  Result<Json> j = parse_json_text(*text, "the manifest");
  if (!j) return Error::invalid(path + ": " + j.error().message);
  try {
    check_file_format(*j, kManifestFormat, kSweepFolderVersion, "a sweep folder's manifest");
    read_fields_or_throw(*j, "", f.manifest, {"format", "version"});
  } catch (const ArchiveFailure& e) {
    return Error::invalid(path + ": " + e.message);
  }
  f.spec = f.manifest.sweep;
  if (Status st = check_sweep(f.spec, f.dir, "sweep"); !st) return Error::invalid(path + ": " + st.error().message);
  f.spec.source_path = path;
  for (const auto& p : f.spec.parameters) f.parameter_paths.push_back(p.path.text);
  f.points = expand_sweep(f.spec);
  // the tasks as they were listed when the folder was made: indices mean the same everywhere
  if (f.manifest.tasks != f.points)
    return Error::invalid(path + ": the tasks listed do not match the sweep's design as this build expands it; "
                          "the folder was made by a different Sinew");
  return f;
}

const char* to_string(TaskState state) {
  const char* w = enum_word(state);
  return w ? w : "missing";
}

Status write_task_status(const SweepFolder& folder, int index, const TaskStatus& s) {
  Json j = {{"format", kStatusFormat}, {"index", index}};
  j.update(write_fields(s));
  return write_file_atomic(folder.status_file(index), j.dump(1) + "\n");
}

TaskStatus read_task_status(const SweepFolder& folder, int index) {
  auto text = read_file(folder.status_file(index));
  if (!text) return TaskStatus{};
  Result<Json> j = parse_json_text(*text, "the status file");
  if (!j || !j->is_object() || j->value("format", Json()) != kStatusFormat) return TaskStatus{};
  TaskStatus s = read_fields_lenient(*j, TaskStatus{});
  // done means the result is there too
  std::error_code ec;
  if (s.state == TaskState::kDone && !fs::exists(folder.result_file(index), ec)) s = TaskStatus{};
  return s;
}

namespace {

// whether a process of this host is alive: it exists and is not a zombie (a supervisor
// killed with its parent is a zombie until something reaps it; a container's init may never)
bool process_alive(long pid) {
  if (kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
  auto stat = read_file("/proc/" + std::to_string(pid) + "/stat");
  if (!stat) return true;  // no /proc: trust kill()
  const size_t paren = stat->rfind(')');
  return !(paren != std::string::npos && paren + 2 < stat->size() && (*stat)[paren + 2] == 'Z');
}

}  // namespace

bool running_task_is_dead(const TaskStatus& s) {
  if (s.state != TaskState::kRunning || s.host != host_name() || s.pid <= 0) return false;
  return !process_alive(s.pid);
}

bool task_needs_run(const TaskStatus& s, bool retry_failed) {
  switch (s.state) {
    case TaskState::kDone: return false;
    case TaskState::kFailed: return retry_failed;
    // running here under a live process: someone else runs it (on another host it cannot be told)
    case TaskState::kRunning: return s.host != host_name() || s.pid <= 0 || !process_alive(s.pid);
    default: return true;
  }
}

std::string utc_now_iso() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace sinew
