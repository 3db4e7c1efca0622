// Sweeps through the built `sinew` binary: local process sweeps (results, table,
// failures, a sweep killed and started again), refusal of invalid sweeps, the
// Slurm script, and a real one-node Slurm (scripts/slurm_local.sh) running the
// issue's six-task sweep as a job array, compared with the same sweep run locally.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../engine/test_robots.hpp"
#include "common/atomic_file.hpp"
#include "io/result_io.hpp"
#include "mesh/mesh_io.hpp"
#include "spec/robot_spec.hpp"
#include "sweep/process.hpp"
#include "sweep/sweep_folder.hpp"

#ifndef SINEW_BINARY
#error "SINEW_BINARY must name the sinew executable"
#endif

extern char** environ;

namespace sinew {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.push_back(cell), cell.clear();
    else cell += c;
  }
  out.push_back(cell);
  return out;
}

// the box robot with a gait short enough that an optimization takes a fraction of a second
class SweepCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    dir_ = fs::temp_directory_path() / ("sinew_sweep_cli_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir_ / "robot");
    testing::BoxRobot robot = testing::make_box_robot();
    robot.spec.body.tet_mesh_path = "box.mesh";
    GaitSpec walk;
    walk.name = "walk";
    walk.timing = {4, 8, 2};
    walk.symmetric = false;
    walk.iterations = 1;
    walk.search_generations = 0;
    walk.target.speed = 0.01;
    robot.spec.gaits["walk"] = walk;
    ASSERT_TRUE(write_medit(file("robot/box.mesh"), robot.mesh).ok());
    ASSERT_TRUE(save_robot(file("robot/box.json"), robot.spec).ok());
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure()) fs::remove_all(dir_, ec);
  }

  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }

  // the issue's six-task example, on the box
  std::string six_task_sweep() const {
    return write("six.sweep.json", R"({"robot": "robot/box.json",
      "task": {"kind": "optimize", "gait": "walk", "iterations": 1},
      "design": "grid",
      "parameters": [{"path": "material.youngs_modulus", "values": [20000, 30000, 45000]},
                     {"path": "gaits.walk.target.speed", "range": [0.01, 0.02], "n": 2, "scale": "linear"}]})");
  }

  CommandOutput sinew(const std::vector<std::string>& args) const {
    std::vector<std::string> argv = {SINEW_BINARY, "--headless"};
    argv.insert(argv.end(), args.begin(), args.end());
    auto out = run_command(argv);
    EXPECT_TRUE(out.ok());
    return out.ok() ? *out : CommandOutput{};
  }

  fs::path dir_;
};

#define EXPECT_EXIT_CODE(run, code) \
  EXPECT_EQ((run).exit.exit_code, code) << describe((run).exit) << "\nstdout:\n" << (run).out << "\nstderr:\n" << (run).err

// every figure of a task's result file, as the table should show it
std::string figure_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

TEST_F(SweepCliTest, ALocalSweepRunsEveryTaskOnceAndTabulatesTheResults) {
  const std::string sweep = six_task_sweep();
  const auto r = sinew({"sweep", sweep, "--out", file("out"), "--jobs", "2"});
  EXPECT_EXIT_CODE(r, 0);
  EXPECT_TRUE(contains(r.out, "6 tasks in")) << r.out;
  EXPECT_TRUE(contains(r.out, "[6/6] done 6, failed 0")) << r.out;
  auto folder = open_sweep_folder(file("out"));
  ASSERT_TRUE(folder.ok()) << folder.error().message;

  // one row per task, the figures under the result file's names and equal to its values
  const auto rows = lines_of(*read_file(file("out/table.csv")));
  ASSERT_EQ(rows.size(), 7u);
  const auto header = cells_of(rows[0]);
  ASSERT_EQ(header[0], "index");
  EXPECT_EQ(header[1], "material.youngs_modulus");
  EXPECT_EQ(header[2], "gaits.walk.target.speed");
  EXPECT_EQ(header[3], "status");
  EXPECT_EQ(header[4], "speed_body_lengths_per_min");
  EXPECT_EQ(header[5], "objective");
  EXPECT_EQ(header[6], "heading_change_deg");
  for (int i = 0; i < 6; ++i) {
    const auto cells = cells_of(rows[i + 1]);
    EXPECT_EQ(cells[0], std::to_string(i));
    EXPECT_EQ(cells[1], std::to_string(i / 2 == 0 ? 20000 : i / 2 == 1 ? 30000 : 45000));
    EXPECT_EQ(cells[2], i % 2 == 0 ? "0.01" : "0.02");
    EXPECT_EQ(cells[3], "done") << rows[i + 1];
    auto result = load_result(folder->result_file(i));
    ASSERT_TRUE(result.ok()) << result.error().message;
    EXPECT_EQ(cells[4], figure_text(result->speed_body_lengths_per_min));
    EXPECT_EQ(cells[5], figure_text(result->objective));
    EXPECT_EQ(cells[6], figure_text(result->heading_change_deg));
    EXPECT_EQ(cells[7], figure_text(result->speed_cycles_3_4));
    // the task ran with its own values
    ASSERT_TRUE(result->gait.has_value());
    EXPECT_DOUBLE_EQ(result->gait->target.speed, i % 2 == 0 ? 0.01 : 0.02);
    EXPECT_EQ(result->iterations.size(), 2u);  // the start and one Gauss-Newton iteration
    EXPECT_TRUE(fs::exists(fs::path(folder->result_file(i)).replace_extension(".csv")));
    EXPECT_EQ(read_task_status(*folder, i).runner, "local");
  }
  EXPECT_TRUE(fs::exists(file("out/plots/objective__material.youngs_modulus.svg")));
  EXPECT_TRUE(fs::exists(file("out/plots/speed_body_lengths_per_min__gaits.walk.target.speed.svg")));

  // started again: nothing runs, nothing changes
  const auto before = fs::last_write_time(folder->result_file(3));
  const auto again = sinew({"sweep", sweep, "--out", file("out")});
  EXPECT_EXIT_CODE(again, 0);
  EXPECT_TRUE(contains(again.out, "6 tasks in")) << again.out;
  EXPECT_TRUE(contains(again.out, "0 to run")) << again.out;
  EXPECT_EQ(fs::last_write_time(folder->result_file(3)), before);

  const auto status = sinew({"sweep-status", file("out")});
  EXPECT_EXIT_CODE(status, 0);
  EXPECT_TRUE(contains(status.out, "6 tasks: 6 done, 0 failed")) << status.out;
}

TEST_F(SweepCliTest, AFailedTaskIsRecordedWithItsReasonAndTheOthersRun) {
  // one Newton iteration to an unreachable tolerance cannot settle the robot
  const std::string sweep = write("fail.sweep.json", R"({"robot": "robot/box.json",
    "task": {"kind": "simulate", "steps": 5}, "design": "zip",
    "parameters": [{"path": "simulation.max_newton_iterations", "values": [1, 30]},
                   {"path": "simulation.newton_tolerance", "values": [1e-14, 1e-6]}]})");
  const auto r = sinew({"sweep", sweep, "--out", file("out"), "--jobs", "2"});
  EXPECT_EXIT_CODE(r, 1);
  EXPECT_TRUE(contains(r.out, "1 task failed")) << r.out;
  auto folder = open_sweep_folder(file("out"));
  ASSERT_TRUE(folder.ok());
  const TaskStatus failed = read_task_status(*folder, 0);
  EXPECT_EQ(failed.state, TaskState::kFailed);
  EXPECT_TRUE(contains(failed.reason, "settling under gravity failed")) << failed.reason;
  EXPECT_EQ(read_task_status(*folder, 1).state, TaskState::kDone);
  EXPECT_TRUE(fs::exists(folder->task_dir(1) + "/trajectory.json"));
  const auto rows = lines_of(*read_file(file("out/table.csv")));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(contains(rows[1], "failed")) << rows[1];
  EXPECT_TRUE(contains(rows[1], "settling under gravity failed")) << rows[1];
  EXPECT_TRUE(contains(rows[2], ",done,")) << rows[2];
  const auto status = sinew({"sweep-status", file("out")});
  EXPECT_TRUE(contains(status.out, "task 0: failed: settling under gravity failed")) << status.out;
  // the failure is recorded: started again it is not rerun unless asked
  EXPECT_TRUE(contains(sinew({"sweep", sweep, "--out", file("out")}).out, "0 to run"));
  EXPECT_TRUE(contains(sinew({"sweep", sweep, "--out", file("out"), "--retry-failed"}).out, "1 to run"));
}

TEST_F(SweepCliTest, ASweepKilledMidwayRunsOnlyWhatIsMissingWhenStartedAgain) {
  // long enough simulate tasks to kill the sweep in the middle of one
  const std::string sweep = write("long.sweep.json", R"({"robot": "robot/box.json",
    "task": {"kind": "simulate", "steps": 400},
    "parameters": [{"path": "material.youngs_modulus", "values": [20000, 25000, 30000, 35000]}]})");
  // in its own process group, so the whole tree can be killed at once (a power loss)
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  const std::string out = file("out");
  std::vector<std::string> args = {SINEW_BINARY, "--headless", "sweep", sweep, "--out", out, "--jobs", "1"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t quiet;
  posix_spawn_file_actions_init(&quiet);
  posix_spawn_file_actions_addopen(&quiet, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, SINEW_BINARY, &quiet, &attr, argv.data(), environ), 0);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&quiet);

  // wait for a task to be done and the next to be running, then kill everything
  const auto t0 = Clock::now();
  int running = -1;
  while (running < 0 && Clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    auto f = open_sweep_folder(out);
    if (!f.ok()) continue;
    for (int i = 1; i < 4 && running < 0; ++i)
      if (read_task_status(*f, i - 1).state == TaskState::kDone && read_task_status(*f, i).state == TaskState::kRunning)
        running = i;
  }
  ASSERT_GE(running, 1) << "no task was seen running after another was done";
  kill(-pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  auto folder = open_sweep_folder(out);
  ASSERT_TRUE(folder.ok());
  int done = 0;
  for (int i = 0; i < 4; ++i) done += read_task_status(*folder, i).state == TaskState::kDone;
  ASSERT_GE(done, 1);
  const TaskStatus stale = read_task_status(*folder, running);
  ASSERT_EQ(stale.state, TaskState::kRunning) << "nobody lived to record it";
  // its process is gone: it counts as missing
  for (int k = 0; k < 100 && !running_task_is_dead(stale); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(running_task_is_dead(stale));
  const std::string result0 = *read_file(folder->result_file(0));
  const auto time0 = fs::last_write_time(folder->result_file(0));

  const auto r = sinew({"sweep", sweep, "--out", out, "--jobs", "2"});
  EXPECT_EXIT_CODE(r, 0);
  EXPECT_TRUE(contains(r.out, std::to_string(4 - done) + " to run")) << r.out;
  EXPECT_EQ(*read_file(folder->result_file(0)), result0);
  EXPECT_EQ(fs::last_write_time(folder->result_file(0)), time0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(read_task_status(*folder, i).state, TaskState::kDone) << i;
}

TEST_F(SweepCliTest, InvalidSweepsAreRefusedBeforeAnythingRuns) {
  const std::string bad = write("bad.sweep.json", R"({"robot": "robot/box.json",
    "task": {"kind": "optimize", "gait": "walk"},
    "parameters": [{"path": "material.poisson_ratio", "values": [0.3, 0.55]}]})");
  auto r = sinew({"sweep", bad, "--out", file("out")});
  EXPECT_EXIT_CODE(r, 2);
  EXPECT_TRUE(contains(r.err, "task 1")) << r.err;
  EXPECT_TRUE(contains(r.err, "material.poisson_ratio")) << r.err;
  EXPECT_FALSE(fs::exists(file("out")));
  r = sinew({"sweep", bad, "--check"});
  EXPECT_EXIT_CODE(r, 2);
  const std::string typo = write("typo.sweep.json", R"({"robot": "robot/box.json",
    "task": {"kind": "optimize", "gait": "walk"},
    "parameters": [{"path": "motors[*].spool_radus", "values": [0.004]}]})");
  r = sinew({"sweep", typo, "--out", file("out")});
  EXPECT_EXIT_CODE(r, 2);
  EXPECT_TRUE(contains(r.err, "motors[0].spool_radus: unknown key")) << r.err;
  EXPECT_TRUE(contains(sinew({"sweep", six_task_sweep(), "--check"}).out, "6 tasks, every one a valid robot file"));
  r = sinew({"sweep-task", file("nowhere"), "--index", "0"});
  EXPECT_EXIT_CODE(r, 2);
  EXPECT_TRUE(contains(r.err, "is not a sweep folder")) << r.err;
}

TEST_F(SweepCliTest, SlurmWritesAReadableJobArrayOfTheTasksStillToRun) {
  const std::string sweep = six_task_sweep();
  auto r = sinew({"sweep", sweep, "--out", file("out"), "--slurm", "--partition", "short", "--time", "00:05:00",
                  "--throttle", "3", "--sbatch-line", "--account=lab"});
  EXPECT_EXIT_CODE(r, 0);
  const std::string script = *read_file(file("out/sweep.sbatch"));
  EXPECT_TRUE(contains(script, "#SBATCH --array=0-5%3\n")) << script;
  EXPECT_TRUE(contains(script, "#SBATCH --partition=short\n")) << script;
  EXPECT_TRUE(contains(script, "#SBATCH --account=lab\n")) << script;
  EXPECT_TRUE(contains(script, "--headless sweep-task \"$DIR\" --index \"$SLURM_ARRAY_TASK_ID\"")) << script;
  EXPECT_TRUE(contains(r.out, "submit it with: sbatch")) << r.out;
  // one task done here: the next script leaves it out
  const auto t = sinew({"sweep-task", file("out"), "--index", "2"});
  EXPECT_EXIT_CODE(t, 0);
  r = sinew({"sweep", sweep, "--out", file("out"), "--slurm"});
  EXPECT_TRUE(contains(*read_file(file("out/sweep.sbatch")), "#SBATCH --array=0-1,3-5\n"));
  // done tasks are not run again
  EXPECT_TRUE(contains(sinew({"sweep-task", file("out"), "--index", "2"}).out, "already done"));
}

// ---------------------------------------------------------------- a real Slurm

// starts the one-node Slurm of scripts/slurm_local.sh and stops it (by pid) when it goes
class LocalSlurm {
 public:
  explicit LocalSlurm(std::string state) : state_(std::move(state)) {}
  ~LocalSlurm() { stop(); }
  std::string start() {
    auto r = run_command({"bash", script(), "start", state_});
    if (!r.ok()) return r.error().message;
    started_ = true;
    if (!r->exit.succeeded()) return describe(r->exit) + ": " + r->err + r->out;
    const std::string prefix = "export SLURM_CONF=";
    const size_t at = r->out.find(prefix);
    if (at == std::string::npos) return "no SLURM_CONF in: " + r->out;
    conf_ = r->out.substr(at + prefix.size());
    conf_ = conf_.substr(0, conf_.find('\n'));
    setenv("SLURM_CONF", conf_.c_str(), 1);
    return "";
  }
  void stop() {
    if (!started_) return;
    started_ = false;
    // the daemons' pids, to check they are gone afterwards
    for (const char* name : {"slurmd.pid", "slurmctld.pid", "munged.pid"})
      if (auto text = read_file(state_ + "/" + name)) pids_.push_back(std::atoi(text->c_str()));
    auto r = run_command({"bash", script(), "stop", state_});
    EXPECT_TRUE(r.ok() && r->exit.succeeded()) << (r.ok() ? r->err : r.error().message);
    unsetenv("SLURM_CONF");
  }
  const std::vector<int>& stopped_pids() const { return pids_; }

 private:
  static std::string script() { return std::string(SINEW_SOURCE_DIR) + "/scripts/slurm_local.sh"; }
  std::string state_, conf_;
  bool started_ = false;
  std::vector<int> pids_;
};

TEST_F(SweepCliTest, SlurmRunsTheSweepAsAJobArrayWithTheSameFiguresAsLocally) {
  if (const char* skip = std::getenv("SINEW_SKIP_SLURM"); skip && std::string(skip) == "1")
    GTEST_SKIP() << "SINEW_SKIP_SLURM=1: the Slurm test was asked to be skipped";
  // CI runs as root with scripts/setup.sh's packages: a Slurm that does not start is a failure
  ASSERT_EQ(geteuid(), 0u) << "the Slurm test starts munged, slurmctld and slurmd, which needs root "
                              "(set SINEW_SKIP_SLURM=1 to skip it deliberately)";
  const std::string sweep = six_task_sweep();
  LocalSlurm slurm(file("slurm_state"));
  const std::string failure = slurm.start();
  ASSERT_EQ(failure, "") << "scripts/slurm_local.sh could not start Slurm";

  const auto t0 = Clock::now();
  const auto r = sinew({"sweep", sweep, "--out", file("cluster"), "--slurm", "--submit"});
  EXPECT_EXIT_CODE(r, 0);
  ASSERT_TRUE(contains(r.out, "submitted job ")) << r.out;
  auto folder = open_sweep_folder(file("cluster"));
  ASSERT_TRUE(folder.ok());
  // submitted again at once: what Slurm has (queued, or running here) is not submitted twice
  const auto again = sinew({"sweep", sweep, "--out", file("cluster"), "--slurm", "--submit"});
  EXPECT_EXIT_CODE(again, 0);
  EXPECT_TRUE(contains(again.out, ", 0 to run")) << again.out;
  EXPECT_FALSE(contains(again.out, "submitted job")) << again.out;
  // wait for every task to be recorded
  bool finished = false;
  while (!finished && Clock::now() - t0 < std::chrono::seconds(240)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    finished = true;
    for (int i = 0; i < 6; ++i) {
      const TaskState s = read_task_status(*folder, i).state;
      finished = finished && (s == TaskState::kDone || s == TaskState::kFailed);
    }
  }
  const double slurm_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto status = sinew({"sweep-status", file("cluster")});
  ASSERT_TRUE(finished) << "the job array did not finish in 240 s:\n" << status.out << status.err;
  EXPECT_TRUE(contains(status.out, "6 tasks: 6 done")) << status.out;
  EXPECT_TRUE(contains(status.out, "Slurm jobs: ")) << status.out;
  for (int i = 0; i < 6; ++i) {
    const TaskStatus s = read_task_status(*folder, i);
    EXPECT_EQ(s.state, TaskState::kDone) << i << ": " << s.reason;
    EXPECT_EQ(s.runner.rfind("slurm ", 0), 0u) << s.runner;
    EXPECT_TRUE(fs::exists(folder->dir + "/slurm")) << i;
  }
  EXPECT_EXIT_CODE(sinew({"sweep-collect", file("cluster")}), 0);
  slurm.stop();
  for (int pid : slurm.stopped_pids()) EXPECT_NE(kill(pid, 0), 0) << "daemon " << pid << " is still running";

  // the same sweep on this machine: the same figures, bit for bit
  const auto t1 = Clock::now();
  EXPECT_EXIT_CODE(sinew({"sweep", sweep, "--out", file("local"), "--jobs", "2"}), 0);
  const double local_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
  auto local = open_sweep_folder(file("local"));
  ASSERT_TRUE(local.ok());
  for (int i = 0; i < 6; ++i) {
    auto a = load_result(folder->result_file(i)), b = load_result(local->result_file(i));
    ASSERT_TRUE(a.ok() && b.ok()) << i;
    EXPECT_EQ(a->objective, b->objective) << i;
    EXPECT_EQ(a->speed_body_lengths_per_min, b->speed_body_lengths_per_min) << i;
    EXPECT_EQ(a->heading_change_deg, b->heading_change_deg) << i;
    EXPECT_EQ(a->speed_cycles_3_4, b->speed_cycles_3_4) << i;
    EXPECT_EQ(a->controls, b->controls) << i;
    EXPECT_EQ(a->robot_hash, b->robot_hash) << i;
  }
  // and the same table, but for the time columns
  const auto ta = lines_of(*read_file(file("cluster/table.csv"))), tb = lines_of(*read_file(file("local/table.csv")));
  ASSERT_EQ(ta.size(), 7u);
  ASSERT_EQ(tb.size(), 7u);
  for (size_t i = 0; i < ta.size(); ++i) {
    auto ca = cells_of(ta[i]), cb = cells_of(tb[i]);
    ASSERT_EQ(ca.size(), cb.size());
    ca.erase(ca.end() - 2), cb.erase(cb.end() - 2);  // "seconds"
    EXPECT_EQ(ca, cb) << ta[i] << "\n" << tb[i];
  }
  std::printf("six tasks: Slurm (submit to the last result) %.1f s, locally on 2 processes %.1f s\n", slurm_seconds,
              local_seconds);
}

}  // namespace
}  // namespace sinew
