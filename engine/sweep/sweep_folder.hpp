#pragma once
// A sweep's folder, DIR: everything a sweep writes is inside it, and everything
// a task needs is in it too, so DIR can sit on a cluster's shared file system and
// the nodes need nothing else (besides the sinew binary):
//   DIR/sweep.json               the manifest: the sweep file (input paths made DIR's), the tasks and their values
//   DIR/inputs/                  copies of the base robot, its mesh, a controls or warm-start file
//   DIR/tasks/0007/robot.json    task 7's robot file (the base robot with task 7's values set)
//   DIR/tasks/0007/result.json   its self-describing result (optimize: "sinew-result"; simulate:
//                                "sinew-trajectory" in trajectory.json and a summary here, sweep/task_summary.hpp;
//                                calibrate: "sinew-calibration"), written atomically
//   DIR/tasks/0007/status.json   running, done, failed (with the reason) or interrupted, written atomically
//   DIR/tasks/0007/log.txt       what the task printed
//   DIR/slurm/                   sweep.sbatch's output files and the job ids submitted
// Task i is always the i-th point of expand_sweep(), on every machine.
#include <map>
#include <span>
#include <string>
#include <vector>

#include "common/json_archive.hpp"
#include "common/result.hpp"
#include "sweep/sweep_spec.hpp"

namespace sinew {

inline constexpr int kSweepFolderVersion = 1;

// DIR/sweep.json ("format": "sinew-sweep-folder"), read strictly: a folder whose manifest
// cannot be read is no sweep folder
struct SweepManifest {
  std::string source;                  // the sweep file as it was given
  SweepSpec sweep;                     // its input paths relative to DIR (inputs/...)
  std::vector<std::string> parameters; // the parameter paths, in order
  std::vector<SweepPoint> tasks;       // as expand_sweep gave them when the folder was made
  std::map<std::string, std::string> inputs;  // NAME of DIR/inputs/NAME -> FNV-1a 64 hash of its bytes
  bool operator==(const SweepManifest&) const = default;
};

template <class V, FieldsOf<SweepManifest> T>
void visit_fields(V& v, T& m) {
  v(Field("source").about("the sweep file as it was given"), m.source);
  v(Field("sweep").about("the sweep file, its input paths made DIR's").required(), m.sweep);
  v(Field("parameters").required(), m.parameters);
  v(Field("tasks").required(), m.tasks);
  v(Field("inputs").about("the copies in DIR/inputs by name, with the hash of their bytes"), m.inputs);
}

struct SweepFolder {
  std::string dir;                          // absolute
  SweepManifest manifest;                   // DIR/sweep.json as stored
  SweepSpec spec;                           // the sweep, its inputs resolved inside DIR
  std::vector<std::string> parameter_paths; // as written, in order
  std::vector<SweepPoint> points;           // task i = points[i]
  int size() const { return static_cast<int>(points.size()); }
  std::string task_dir(int index) const;    // DIR/tasks/0007
  std::string robot_file(int index) const;  // .../robot.json
  std::string result_file(int index) const; // .../result.json
  std::string status_file(int index) const; // .../status.json
  std::string log_file(int index) const;    // .../log.txt
  std::string name() const;                 // the folder's name
};

// checks every task of the sweep (its robot file through the strict reader) and then
// writes DIR's manifest, inputs and task robot files; if DIR already holds this same
// sweep it is reused as it is (so a sweep started again runs only what is missing), if
// it holds a different one that is an error
Result<SweepFolder> prepare_sweep_folder(const SweepSpec& spec, const std::string& dir);
// reads DIR/sweep.json
Result<SweepFolder> open_sweep_folder(const std::string& dir);

enum class TaskState { kMissing, kRunning, kDone, kFailed, kInterrupted };
inline std::span<const EnumWord<TaskState>> enum_words(TaskState) {
  static constexpr EnumWord<TaskState> w[] = {{TaskState::kMissing, "missing"},
                                              {TaskState::kRunning, "running"},
                                              {TaskState::kDone, "done"},
                                              {TaskState::kFailed, "failed"},
                                              {TaskState::kInterrupted, "interrupted"}};
  return w;
}
const char* to_string(TaskState state);

// DIR/tasks/0007/status.json ("format": "sinew-sweep-task-status", with the task's "index")
struct TaskStatus {
  TaskState state = TaskState::kMissing;
  std::string reason;      // failed / interrupted: why
  int exit_code = 0;       // of the task's worker process
  double seconds = 0;      // the task's own wall time (worker start to end)
  std::string host;        // where it ran
  int pid = 0;             // running: the supervising process
  std::string started, finished;  // UTC, ISO 8601
  std::string runner;      // "local" or "slurm <job>_<index>"
  bool operator==(const TaskStatus&) const = default;
};

template <class V, FieldsOf<TaskStatus> T>
void visit_fields(V& v, T& s) {
  v(Field("state"), s.state);
  v(Field("reason").omit_default(), s.reason);
  v(Field("exit_code"), s.exit_code);
  v(Field("seconds").in("s").ge(0), s.seconds);
  v(Field("host"), s.host);
  v(Field("pid").about("the supervising process while running").ge(0).omit_default(), s.pid);
  v(Field("started"), s.started);
  v(Field("finished").omit_default(), s.finished);
  v(Field("runner").omit_default(), s.runner);
}

Status write_task_status(const SweepFolder& folder, int index, const TaskStatus& status);  // atomic
// read leniently: a status file cut short or damaged counts as missing (the task runs again),
// and a field it cannot read keeps its default. kMissing if absent, unreadable or of another format
TaskStatus read_task_status(const SweepFolder& folder, int index);

// whether a task still needs to run: not done and (unless retry_failed) not failed. A
// "running" task counts as missing unless its process is alive on this host (then another
// sweep of the same folder runs it)
bool task_needs_run(const TaskStatus& status, bool retry_failed);
// a running status on this host whose process has died
bool running_task_is_dead(const TaskStatus& status);

std::string utc_now_iso();
std::string host_name();

}  // namespace sinew
