#include "sweep/sweep_folder.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>

#include "common/atomic_file.hpp"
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

  SweepJson hashes() const {
    SweepJson h = SweepJson::object();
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

// the parts of a manifest that say which sweep it is (not where it was started from)
SweepJson identity(const SweepJson& manifest) {
  SweepJson id = SweepJson::object();
  for (const char* k : {"version", "sweep", "parameters", "tasks", "inputs"})
    if (manifest.contains(k)) id[k] = manifest[k];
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
  SweepJson base_robot = SweepJson::parse(*base_bytes);
  const std::string robot_dir = fs::path(spec.robot_path).parent_path().string();

  InputCopies inputs(dir);
  SweepJson sweep = spec.text_json;
  auto robot_copy = inputs.add(spec.robot_path, fs::path(spec.robot_path).filename().string());
  if (!robot_copy) return robot_copy.error();
  sweep["robot"] = *robot_copy;
  if (!spec.task.controls.empty()) {
    auto c = inputs.add(spec.task.controls, "controls" + fs::path(spec.task.controls).extension().string());
    if (!c) return c.error();
    sweep["task"]["controls"] = *c;
  }
  if (!spec.task.tracking.empty()) {
    auto t = inputs.add(spec.task.tracking, "tracking" + fs::path(spec.task.tracking).extension().string());
    if (!t) return t.error();
    sweep["task"]["tracking"] = *t;
  }
  if (!spec.task.warm_start.empty()) {
    auto w = inputs.add(spec.task.warm_start, "warm_start.json");
    if (!w) return w.error();
    sweep["task"]["warm_start"] = *w;
  }

  // every task's robot file, judged before anything is written
  const std::vector<SweepPoint> points = expand_sweep(spec);
  std::vector<std::string> robots;
  for (const SweepPoint& pt : points) {
    auto robot = robot_for_task(spec, base_robot, pt);
    if (!robot) return robot.error();
    // the body mesh: a copy in DIR/inputs, named from the task's folder
    SweepJson& body = (*robot)["body"];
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

  SweepJson manifest;
  manifest["format"] = kManifestFormat;
  manifest["version"] = kSweepFolderVersion;
  manifest["source"] = spec.source_path;
  manifest["sweep"] = sweep;
  manifest["parameters"] = SweepJson::array();
  for (const auto& p : spec.parameters) manifest["parameters"].push_back(p.path.text);
  manifest["tasks"] = SweepJson::array();
  for (const SweepPoint& pt : points) manifest["tasks"].push_back({{"index", pt.index}, {"values", pt.values}});
  manifest["inputs"] = inputs.hashes();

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
  if (Status st = write_file_atomic(manifest_path, manifest.dump(2) + "\n"); !st) return st.error();
  return open_sweep_folder(dir);
}

Result<SweepFolder> open_sweep_folder(const std::string& dir_in) {
  SweepFolder f;
  f.dir = folder_absolute(dir_in);
  const std::string path = (fs::path(f.dir) / "sweep.json").string();
  auto text = read_file(path);
  if (!text) return Error::invalid(dir_in + " is not a sweep folder (" + text.error().message + ")");
  try {
    f.manifest = SweepJson::parse(*text);
  } catch (const std::exception& e) {
    return Error::invalid(path + ": not valid JSON (" + e.what() + ")");
  }
  if (!f.manifest.is_object() || f.manifest.value("format", "") != kManifestFormat)
    return Error::invalid(path + ": not a sweep folder's manifest (\"format\" is not \"" + std::string(kManifestFormat) + "\")");
  if (f.manifest.value("version", 0) > kSweepFolderVersion)
    return Error::invalid(path + ": written by a newer Sinew (version " + f.manifest["version"].dump() + ")");
  auto spec = parse_sweep_json(f.manifest["sweep"].dump(), f.dir, path);
  if (!spec) return spec.error();
  f.spec = std::move(*spec);
  for (const auto& p : f.spec.parameters) f.parameter_paths.push_back(p.path.text);
  f.points = expand_sweep(f.spec);
  // the tasks as they were listed when the folder was made: indices mean the same everywhere
  const SweepJson& tasks = f.manifest["tasks"];
  bool same = tasks.is_array() && tasks.size() == f.points.size();
  for (size_t i = 0; same && i < f.points.size(); ++i)
    same = tasks[i].value("index", -1) == f.points[i].index && tasks[i]["values"] == SweepJson(f.points[i].values);
  if (!same)
    return Error::invalid(path + ": the tasks listed do not match the sweep's design as this build expands it; "
                          "the folder was made by a different Sinew");
  return f;
}

const char* to_string(TaskState state) {
  switch (state) {
    case TaskState::kMissing: return "missing";
    case TaskState::kRunning: return "running";
    case TaskState::kDone: return "done";
    case TaskState::kFailed: return "failed";
    case TaskState::kInterrupted: return "interrupted";
  }
  return "missing";
}

Status write_task_status(const SweepFolder& folder, int index, const TaskStatus& s) {
  SweepJson j;
  j["format"] = kStatusFormat;
  j["index"] = index;
  j["state"] = to_string(s.state);
  if (!s.reason.empty()) j["reason"] = s.reason;
  j["exit_code"] = s.exit_code;
  j["seconds"] = s.seconds;
  j["host"] = s.host;
  if (s.pid) j["pid"] = s.pid;
  j["started"] = s.started;
  if (!s.finished.empty()) j["finished"] = s.finished;
  if (!s.runner.empty()) j["runner"] = s.runner;
  return write_file_atomic(folder.status_file(index), j.dump(1) + "\n");
}

TaskStatus read_task_status(const SweepFolder& folder, int index) {
  TaskStatus s;
  auto text = read_file(folder.status_file(index));
  if (!text) return s;
  try {
    const SweepJson j = SweepJson::parse(*text);
    if (j.value("format", "") != kStatusFormat) return s;
    const std::string state = j.value("state", "");
    for (TaskState t : {TaskState::kRunning, TaskState::kDone, TaskState::kFailed, TaskState::kInterrupted})
      if (state == to_string(t)) s.state = t;
    s.reason = j.value("reason", "");
    s.exit_code = j.value("exit_code", 0);
    s.seconds = j.value("seconds", 0.0);
    s.host = j.value("host", "");
    s.pid = j.value("pid", 0L);
    s.started = j.value("started", "");
    s.finished = j.value("finished", "");
    s.runner = j.value("runner", "");
  } catch (const std::exception&) {
    return TaskStatus{};
  }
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
