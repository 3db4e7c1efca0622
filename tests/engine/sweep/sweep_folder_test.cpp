// The sweep folder (manifest, inputs, task robot files, statuses, their field lists), the
// task supervisor and the local pool with stand-in task processes (shell scripts that
// succeed, fail, crash or hang), the table, and the Slurm script.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include "../field_test_util.hpp"
#include "common/atomic_file.hpp"
#include "spec/robot_spec.hpp"
#include "sweep/collect.hpp"
#include "sweep/local_pool.hpp"
#include "sweep/process.hpp"
#include "sweep/slurm.hpp"
#include "sweep/sweep_folder.hpp"
#include "sweep/task_runner.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;
using testing::expect_round_trip;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class SweepFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    root_ = fs::temp_directory_path() / ("sinew_sweep_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(root_);
    // the tripod, beside its own copy of the mesh, so the folder must copy it from here
    fs::create_directories(root_ / "robots");
    fs::copy_file(std::string(SINEW_SOURCE_DIR) + "/assets/meshes/tripod.mesh", root_ / "robots" / "tripod.mesh");
    auto text = read_file(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
    ASSERT_TRUE(text.ok());
    Json robot = Json::parse(*text);
    robot["body"]["tet_mesh"] = "tripod.mesh";
    write("robots/tripod.json", robot.dump(2));
    write("sweep.json", R"({"robot": "robots/tripod.json", "task": {"kind": "simulate", "steps": 3},
      "parameters": [{"path": "material.youngs_modulus", "values": [20000, 30000]},
                     {"path": "motors[*].spool_radius", "values": [0.004, 0.005, 0.006]}]})");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  std::string file(const std::string& name) const { return (root_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(file(name), std::ios::binary) << text; }
  SweepFolder prepare(const std::string& dir = "out") {
    auto spec = load_sweep(file("sweep.json"));
    EXPECT_TRUE(spec.ok()) << spec.error().message;
    auto folder = prepare_sweep_folder(*spec, file(dir));
    EXPECT_TRUE(folder.ok()) << folder.error().message;
    return *folder;
  }
  // an executable shell script
  std::string script(const std::string& name, const std::string& body) const {
    write(name, "#!/bin/bash\n" + body);
    fs::permissions(file(name), fs::perms::owner_all);
    return file(name);
  }
  fs::path root_;
};

TEST_F(SweepFolderTest, HoldsEverythingATaskNeeds) {
  const SweepFolder f = prepare();
  ASSERT_EQ(f.size(), 6);
  EXPECT_EQ(f.parameter_paths, (std::vector<std::string>{"material.youngs_modulus", "motors[*].spool_radius"}));
  EXPECT_TRUE(fs::exists(f.dir + "/inputs/tripod.json"));
  EXPECT_TRUE(fs::exists(f.dir + "/inputs/tripod.mesh"));
  // the base robot's folder may go away: the tasks read only DIR
  fs::remove_all(root_ / "robots");
  for (int i = 0; i < f.size(); ++i) {
    auto robot = load_robot(f.robot_file(i));
    ASSERT_TRUE(robot.ok()) << robot.error().message;
    EXPECT_EQ(robot->material.youngs_modulus, f.points[i].values[0].get<double>());
    for (const auto& m : robot->motors) EXPECT_EQ(m.spool_radius, f.points[i].values[1].get<double>());
    EXPECT_EQ(read_task_status(f, i).state, TaskState::kMissing);
  }
  EXPECT_EQ(f.task_dir(3), f.dir + "/tasks/0003");
  // opened again: the same tasks
  auto again = open_sweep_folder(f.dir);
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->size(), 6);
  EXPECT_EQ(again->points[5].values, f.points[5].values);
}

TEST_F(SweepFolderTest, TheSameSweepReusesItsFolderAnotherIsRefused) {
  SweepFolder f = prepare();
  TaskStatus done;
  done.state = TaskState::kDone;
  ASSERT_TRUE(write_task_status(f, 2, done).ok());
  ASSERT_TRUE(write_file_atomic(f.result_file(2), "{}").ok());
  // run from another folder: the same sweep
  const fs::path cwd = fs::current_path();
  fs::current_path(root_);
  auto spec = load_sweep("sweep.json");
  fs::current_path(cwd);
  ASSERT_TRUE(spec.ok());
  auto reused = prepare_sweep_folder(*spec, f.dir);
  ASSERT_TRUE(reused.ok()) << reused.error().message;
  EXPECT_EQ(read_task_status(*reused, 2).state, TaskState::kDone);
  EXPECT_EQ(tasks_to_run(*reused, false), (std::vector<int>{0, 1, 3, 4, 5}));

  // other values, or a changed robot: refused
  write("sweep.json", R"({"robot": "robots/tripod.json", "task": {"kind": "simulate", "steps": 3},
      "parameters": [{"path": "material.youngs_modulus", "values": [20000, 31000]}]})");
  auto other = prepare_sweep_folder(*load_sweep(file("sweep.json")), f.dir);
  ASSERT_FALSE(other.ok());
  EXPECT_TRUE(contains(other.error().message, "holds a different sweep")) << other.error().message;
  // a folder with other things in it
  fs::create_directories(root_ / "busy");
  write("busy/notes.txt", "mine");
  auto busy = prepare_sweep_folder(*load_sweep(file("sweep.json")), file("busy"));
  ASSERT_FALSE(busy.ok());
  EXPECT_TRUE(contains(busy.error().message, "not empty")) << busy.error().message;
  // an invalid task writes nothing
  write("sweep.json", R"({"robot": "robots/tripod.json", "task": {"kind": "simulate"},
      "parameters": [{"path": "material.poisson_ratio", "values": [0.3, 0.7]}]})");
  auto invalid = prepare_sweep_folder(*load_sweep(file("sweep.json")), file("never"));
  ASSERT_FALSE(invalid.ok());
  EXPECT_TRUE(contains(invalid.error().message, "task 1")) << invalid.error().message;
  EXPECT_TRUE(contains(invalid.error().message, "material.poisson_ratio")) << invalid.error().message;
  EXPECT_FALSE(fs::exists(file("never")));
}

TEST_F(SweepFolderTest, StatusFilesRoundTripAndDeadRunnersCountAsMissing) {
  const SweepFolder f = prepare();
  TaskStatus s;
  s.state = TaskState::kFailed;
  s.reason = "crashed: killed by signal 11 (Segmentation fault)";
  s.exit_code = 139;
  s.seconds = 1.5;
  s.host = host_name();
  s.started = utc_now_iso();
  ASSERT_TRUE(write_task_status(f, 1, s).ok());
  const TaskStatus r = read_task_status(f, 1);
  EXPECT_EQ(r.state, TaskState::kFailed);
  EXPECT_EQ(r.reason, s.reason);
  EXPECT_EQ(r.exit_code, 139);
  EXPECT_EQ(r.seconds, 1.5);
  EXPECT_FALSE(task_needs_run(r, false));
  EXPECT_TRUE(task_needs_run(r, true));
  // done without its result is not done
  s.state = TaskState::kDone;
  ASSERT_TRUE(write_task_status(f, 0, s).ok());
  EXPECT_EQ(read_task_status(f, 0).state, TaskState::kMissing);
  // running on this host under a pid that no longer exists
  pid_t gone = fork();
  if (gone == 0) _exit(0);
  wait_process(gone);
  s.state = TaskState::kRunning;
  s.pid = gone;
  ASSERT_TRUE(write_task_status(f, 4, s).ok());
  EXPECT_TRUE(running_task_is_dead(read_task_status(f, 4)));
  EXPECT_TRUE(task_needs_run(read_task_status(f, 4), false));
  // exited but not reaped (its parent killed too, and a container's init that never reaps): dead as well
  pid_t zombie = fork();
  if (zombie == 0) _exit(0);
  for (int k = 0; k < 200; ++k) {
    auto stat = read_file("/proc/" + std::to_string(zombie) + "/stat");
    if (stat && stat->find(") Z") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  s.pid = zombie;
  ASSERT_TRUE(write_task_status(f, 4, s).ok());
  EXPECT_TRUE(running_task_is_dead(read_task_status(f, 4)));
  EXPECT_TRUE(task_needs_run(read_task_status(f, 4), false));
  wait_process(zombie);
  // alive on this host: another sweep of the folder runs it
  s.pid = getpid();
  ASSERT_TRUE(write_task_status(f, 4, s).ok());
  EXPECT_FALSE(running_task_is_dead(read_task_status(f, 4)));
  EXPECT_FALSE(task_needs_run(read_task_status(f, 4), false));
  // on another host it cannot be told: it runs
  s.host = "elsewhere";
  ASSERT_TRUE(write_task_status(f, 4, s).ok());
  EXPECT_TRUE(task_needs_run(read_task_status(f, 4), false));
}

TEST(SweepFolderFields, EveryMemberIsListedAndEveryFieldRoundTrips) {
  EXPECT_EQ(member_count<TaskStatus>(), field_count<TaskStatus>());
  EXPECT_EQ(member_count<SweepManifest>(), field_count<SweepManifest>());
  TaskStatus s;
  s.state = TaskState::kInterrupted;
  s.reason = "stopped by SIGTERM";
  s.exit_code = 143;
  s.seconds = 2.5;
  s.host = "node7";
  s.pid = 4242;
  s.started = "2026-01-02T03:04:05Z";
  s.finished = "2026-01-02T03:04:08Z";
  s.runner = "slurm 77_3";
  expect_round_trip(s);
  SweepManifest m;
  m.source = "../six.sweep.json";
  m.sweep.robot_path = "inputs/tripod.json";
  m.sweep.task.gait = "walk";
  SweepParameter p;
  p.path = *parse_field_path("ground.friction");
  p.values = std::vector<Json>{Json(100), Json(200)};
  m.sweep.parameters = {p};
  m.parameters = {"ground.friction"};
  m.tasks = {SweepPoint{0, {Json(100)}}, SweepPoint{1, {Json(200)}}};
  m.inputs = {{"tripod.json", "0123456789abcdef"}};
  expect_round_trip(m);
}

TEST_F(SweepFolderTest, AStatusIsReadLenientlyAndADamagedOneCountsAsMissing) {
  const SweepFolder f = prepare();
  ASSERT_TRUE(write_file_atomic(f.result_file(1), "{}").ok());
  TaskStatus s;
  s.state = TaskState::kDone;
  s.reason = "r";
  s.exit_code = 3;
  s.seconds = 2;
  s.host = "h";
  s.pid = 42;
  s.started = "2026-01-02T03:04:05Z";
  s.finished = "2026-01-02T03:04:08Z";
  s.runner = "local";
  ASSERT_TRUE(write_task_status(f, 1, s).ok());
  EXPECT_TRUE(read_task_status(f, 1) == s);
  // the format and the task's index first, then the fields
  const Json j = Json::parse(*read_file(f.status_file(1)));
  EXPECT_EQ(j.begin().key(), "format");
  EXPECT_EQ(j["format"], "sinew-sweep-task-status");
  EXPECT_EQ(j["index"], 1);
  EXPECT_EQ(j["state"], "done");
  // a field it cannot read keeps its default, a key it does not know is passed over
  write("out/tasks/0001/status.json", R"({"format": "sinew-sweep-task-status", "index": 1, "state": "failed",
    "reason": "r", "exit_code": "three", "seconds": -1, "from_a_newer_sinew": 1})");
  TaskStatus r = read_task_status(f, 1);
  EXPECT_EQ(r.state, TaskState::kFailed);
  EXPECT_EQ(r.reason, "r");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.seconds, 0);
  // cut short, of another format, not an object or in an unknown state: missing (the task runs again)
  for (const char* text : {R"({"format": "sinew-sweep-task-status", "state": "fail)", R"({"format": "other", "state": "failed"})",
                           R"(["failed"])", R"({"format": "sinew-sweep-task-status", "state": "finished"})", ""}) {
    write("out/tasks/0001/status.json", text);
    EXPECT_EQ(read_task_status(f, 1).state, TaskState::kMissing) << text;
  }
}

TEST_F(SweepFolderTest, TheManifestIsReadStrictly) {
  const SweepFolder f = prepare();
  const std::string path = f.dir + "/sweep.json";
  const Json m = Json::parse(*read_file(path));
  std::vector<std::string> keys;
  for (const auto& item : m.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "version", "source", "sweep", "parameters", "tasks", "inputs"}));
  EXPECT_EQ(m["sweep"]["robot"], "inputs/tripod.json");
  const auto refused = [&](const std::function<void(Json&)>& change, const std::string& message) {
    Json bad = m;
    change(bad);
    write("out/sweep.json", bad.dump(2));
    auto r = open_sweep_folder(f.dir);
    ASSERT_FALSE(r.ok()) << bad.dump();
    EXPECT_EQ(r.error().message, path + ": " + message);
  };
  refused([](Json& j) { j["sweep"]["task"]["stpes"] = 3; },
          "sweep.task.stpes: unknown key (expected one of: kind, gait, iterations, method, warm_start, controls, steps, "
          "settle, tracking, fit, align, time_offset)");
  refused([](Json& j) { j["extra"] = 1; },
          "extra: unknown key (expected one of: format, version, source, sweep, parameters, tasks, inputs)");
  refused([](Json& j) { j["tasks"] = Json::object(); }, "tasks: expected an array, got object");
  refused([](Json& j) { j["tasks"][0]["index"] = "0"; }, "tasks[0].index: expected an integer, got string");
  refused([](Json& j) { j["inputs"]["tripod.json"] = 7; }, "inputs.tripod.json: expected a string, got number");
  refused([](Json& j) { j["sweep"]["robot"] = "inputs/gone.json"; },
          "sweep.robot: 'inputs/gone.json' not found (looked for " + f.dir +
              "/inputs/gone.json; paths are relative to the sweep file)");
  refused([](Json& j) { j["tasks"][1]["values"][0] = 1; },
          "the tasks listed do not match the sweep's design as this build expands it; the folder was made by a "
          "different Sinew");
  refused([](Json& j) { j["format"] = "sinew-sweep"; },
          "format: not a sweep folder's manifest (expected \"format\": \"sinew-sweep-folder\", got string \"sinew-sweep\")");
  write("out/sweep.json", m.dump(2));
  EXPECT_TRUE(open_sweep_folder(f.dir).ok());
}

TEST_F(SweepFolderTest, TheSupervisorRecordsSuccessFailureCrashAndInterruption) {
  const SweepFolder f = prepare();
  // a stand-in worker (run as WORKER --headless sweep-task DIR --index I --worker): $3 is DIR, $5 the index
  const std::string worker = script("worker.sh", R"SH(
d="$3/tasks/$(printf %04d "$5")"
echo "worker for task $5"
case "$5" in
  0) echo '{"objective": 1.5}' > "$d/result.json" ;;
  1) kill -SEGV $$ ;;
  2) echo -n "step 3 did not converge" > "$d/error.txt"; exit 1 ;;
  3) exit 0 ;;
  4) exec sleep 30 ;;
esac
)SH");
  SuperviseOptions o;
  o.executable = worker;
  TaskStatus s = supervise_sweep_task(f, 0, o);
  EXPECT_EQ(s.state, TaskState::kDone);
  EXPECT_EQ(read_task_status(f, 0).state, TaskState::kDone);
  EXPECT_TRUE(contains(*read_file(f.log_file(0)), "worker for task 0"));
  s = supervise_sweep_task(f, 1, o);
  EXPECT_EQ(s.state, TaskState::kFailed);
  EXPECT_TRUE(contains(s.reason, "crashed: killed by signal 11")) << s.reason;
  s = supervise_sweep_task(f, 2, o);
  EXPECT_EQ(s.state, TaskState::kFailed);
  EXPECT_EQ(s.reason, "step 3 did not converge");
  EXPECT_EQ(s.exit_code, 1);
  s = supervise_sweep_task(f, 3, o);
  EXPECT_EQ(s.state, TaskState::kFailed);
  EXPECT_TRUE(contains(s.reason, "without a result")) << s.reason;
  // SIGTERM (Slurm's time limit, scancel, a stopped sweep) while the worker runs
  std::thread stopper([&] {
    for (int k = 0; k < 500 && read_task_status(f, 4).state != TaskState::kRunning; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    kill(getpid(), SIGTERM);
  });
  const auto t0 = std::chrono::steady_clock::now();
  s = supervise_sweep_task(f, 4, o);
  stopper.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_EQ(s.state, TaskState::kInterrupted);
  EXPECT_TRUE(contains(s.reason, "SIGTERM")) << s.reason;
  EXPECT_TRUE(task_needs_run(read_task_status(f, 4), false));
  // a rerun of a task removes the earlier result first
  ASSERT_TRUE(write_file_atomic(f.result_file(3), "{}").ok());
  s = supervise_sweep_task(f, 3, o);
  EXPECT_EQ(s.state, TaskState::kFailed);
}

TEST_F(SweepFolderTest, TheLocalPoolRunsWhatIsMissingAndSurvivesCrashes) {
  const SweepFolder f = prepare();
  // a stand-in for `sinew --headless sweep-task DIR --index i`: records its own status,
  // except task 1, which dies without a word
  const std::string task = script("task.sh", R"SH(
d="$3/tasks/$(printf %04d "$5")"
if [ "$5" = 1 ]; then kill -KILL $$; fi
sleep 0.2
echo '{"format": "sinew-sweep-simulation", "version": 1, "steps": 3, "complete": true, "speed_body_lengths_per_min": 2.5}' > "$d/result.json"
echo "{\"format\": \"sinew-sweep-task-status\", \"index\": $5, \"state\": \"done\", \"seconds\": 0.25}" > "$d/status.json"
)SH");
  LocalSweepOptions o;
  o.jobs = 3;
  o.executable = task;
  int progress_calls = 0, most_running = 0;
  o.on_progress = [&](const LocalSweepProgress& p) {
    ++progress_calls;
    most_running = std::max(most_running, p.running);
  };
  LocalSweepSummary s = run_sweep_locally(f, o);
  EXPECT_EQ(s.done, 5);
  EXPECT_EQ(s.failed, 1);
  EXPECT_EQ(most_running, 3);  // three at a time (each takes 0.2 s), never more
  EXPECT_GT(progress_calls, 6);
  const TaskStatus crashed = read_task_status(f, 1);
  EXPECT_EQ(crashed.state, TaskState::kFailed);
  EXPECT_TRUE(contains(crashed.reason, "killed by signal 9")) << crashed.reason;

  // started again: nothing to run; with retry_failed only the failed one
  s = run_sweep_locally(f, o);
  EXPECT_EQ(s.skipped, 6);
  EXPECT_EQ(s.done + s.failed, 0);
  o.retry_failed = true;
  s = run_sweep_locally(f, o);
  EXPECT_EQ(s.skipped, 5);
  EXPECT_EQ(s.failed, 1);

  // the table: figures under the result file's names (a simulate task has only its speed), the reason of the failure
  const SweepTable t = collect_sweep(f);
  ASSERT_EQ(t.rows.size(), 6u);
  EXPECT_EQ(t.count(TaskState::kDone), 5);
  const std::string csv = sweep_table_csv(t);
  std::istringstream lines(csv);
  std::string header, row0, row1;
  std::getline(lines, header);
  std::getline(lines, row0);
  std::getline(lines, row1);
  EXPECT_EQ(header, "index,material.youngs_modulus,motors[*].spool_radius,status,speed_body_lengths_per_min,objective,"
                    "heading_change_deg,speed_cycles_3_4_body_lengths_per_min,max_tilt_deg,seconds,reason");
  EXPECT_EQ(row0, "0,20000,0.004,done,2.5,,,,,0.25,");
  EXPECT_TRUE(contains(row1, "1,20000,0.005,failed,,,,,,")) << row1;
  EXPECT_TRUE(contains(row1, "killed by signal 9")) << row1;

  // the editor's table: sorted by a column, numbers as numbers, empty cells last either way
  ASSERT_EQ(sweep_column_count(t), 11);
  EXPECT_EQ(sweep_column_name(t, 2), "motors[*].spool_radius");
  EXPECT_EQ(sweep_column_name(t, 4), "speed_body_lengths_per_min");
  EXPECT_EQ(sweep_cell_text(t, t.rows[4], 2), "0.005");
  EXPECT_EQ(sorted_sweep_rows(t, 2, true), (std::vector<int>{2, 5, 1, 4, 0, 3}));  // spool radius, largest first
  const std::vector<int> by_speed = sorted_sweep_rows(t, 4, false);
  EXPECT_EQ(by_speed.back(), 1);  // the failed task has none
  EXPECT_EQ(sorted_sweep_rows(t, 4, true).back(), 1);
  EXPECT_EQ(sorted_sweep_rows(t, 3, false).back(), 1);  // "done" < "failed"
}

TEST_F(SweepFolderTest, AStoppedPoolInterruptsItsTasksAndTheyRunAgain) {
  const SweepFolder f = prepare();
  // each task supervises a sleeping worker: the real supervisor, a stand-in worker
  const std::string worker = script("worker.sh", "exec sleep 30\n");
  const std::string task = script("task.sh", "exec " + std::string(SWEEP_TEST_SUPERVISOR) + " \"$3\" \"$5\" " + worker + "\n");
  std::atomic<bool> stop{false};
  LocalSweepOptions o;
  o.jobs = 2;
  o.executable = task;
  o.stop = &stop;
  std::thread stopper([&] {
    for (int k = 0; k < 500 && !(read_task_status(f, 0).state == TaskState::kRunning &&
                                 read_task_status(f, 1).state == TaskState::kRunning); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    stop.store(true);
  });
  const LocalSweepSummary s = run_sweep_locally(f, o);
  stopper.join();
  EXPECT_TRUE(s.stopped);
  EXPECT_EQ(s.interrupted, 2);
  EXPECT_EQ(s.done + s.failed, 0);
  EXPECT_EQ(read_task_status(f, 0).state, TaskState::kInterrupted);
  EXPECT_EQ(read_task_status(f, 2).state, TaskState::kMissing);  // never started
  EXPECT_EQ(tasks_to_run(f, false).size(), 6u);
}

TEST_F(SweepFolderTest, TheSlurmScriptRunsEachArrayIndexAsItsTask) {
  const SweepFolder f = prepare();
  EXPECT_EQ(slurm_array_ranges({0, 1, 2, 3, 4, 5}), "0-5");
  EXPECT_EQ(slurm_array_ranges({1, 3, 4, 9}), "1,3-4,9");
  SlurmOptions o;
  o.executable = "/opt/sinew/bin/sinew";
  o.partition = "short";
  o.time_limit = "00:10:00";
  o.throttle = 4;
  o.extra = {"--account=lab", "#SBATCH --qos=low"};
  const std::string s = sbatch_script(f, {0, 2, 3, 4, 5}, o);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  for (const std::string& line : std::vector<std::string>{
           "#SBATCH --array=0,2-5%4\n", "#SBATCH --partition=short\n", "#SBATCH --time=00:10:00\n",
        "#SBATCH --cpus-per-task=1\n", "#SBATCH --account=lab\n", "#SBATCH --qos=low\n",
        "#SBATCH --output=" + f.dir + "/slurm/%A_%a.out\n", "SINEW='/opt/sinew/bin/sinew'\n", "DIR='" + f.dir + "'\n",
        std::string("exec \"$SINEW\" --headless sweep-task \"$DIR\" --index \"$SLURM_ARRAY_TASK_ID\"\n")})
    EXPECT_TRUE(contains(s, line)) << line << "\nin\n" << s;
  // run as bash would, with a stand-in sinew: index 3 is task 3
  o.executable = script("echo.sh", "echo \"$@\"\n");
  ASSERT_TRUE(write_file_atomic(f.dir + "/sweep.sbatch", sbatch_script(f, {3}, o)).ok());
  const std::string cmd = "SLURM_ARRAY_TASK_ID=3 bash " + f.dir + "/sweep.sbatch";
  auto out = run_command({"bash", "-c", cmd});
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->out, "--headless sweep-task " + f.dir + " --index 3\n");
}

}  // namespace
}  // namespace sinew
