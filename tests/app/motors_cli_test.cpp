// `sinew --headless play` and `motors` as a user runs them: a dry run of the
// shipped Puppy walk, the errors for a missing port and for a result beyond the
// motors' limits, a real-time play against the RoboClaw emulator on a pty, a
// Ctrl-C in the middle, and the controller listing.
#include <signal.h>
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

#include "common/atomic_file.hpp"
#include "emulator/roboclaw_emulator.hpp"
#include "motor_test_util.hpp"
#include "io/result_io.hpp"
#include "motors/motor_map.hpp"
#include "motors/roboclaw_protocol.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::RoboclawEmulator;

const std::string kPuppy = std::string(SINEW_SOURCE_DIR) + "/robots/puppy.json";
const std::string kPuppyWalk = std::string(SINEW_SOURCE_DIR) + "/robots/puppy_walk_result.json";

struct CommandRun {
  int exit_code = -1;
  std::string out, err;
};

class MotorsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    static int n = 0;
    dir_ = fs::temp_directory_path() / ("sinew_motors_cli_" + std::to_string(getpid()) + "_" + std::to_string(n++));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  CommandRun sinew(const std::string& args) const {
    const std::string cmd = std::string("'") + SINEW_BINARY + "' " + args + " >'" + file("out.txt") + "' 2>'" + file("err.txt") + "'";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(file("out.txt")), slurp(file("err.txt"))};
  }
  // a short Puppy result: 2 prep + 2 x 4 cycle steps, every motor a gentle ramp;
  // `bad` puts one value beyond the limits
  std::string short_result(bool bad = false) const {
    auto walk = load_result(kPuppyWalk);
    EXPECT_TRUE(walk.ok());
    ResultRecord r = *walk;
    r.robot_path = kPuppy;
    r.gait = GaitSettings{};
    r.gait->timing.prep_steps = 2;
    r.gait->timing.cycle_steps = 4;
    const int K = 10, M = static_cast<int>(r.motor_names.size());
    r.controls.resize(K, M);
    for (int k = 0; k < K; ++k)
      for (int m = 0; m < M; ++m) r.controls(k, m) = 0.001 * (k < 2 ? k + 1 : 2 + (k - 2) % 4 * 0.5);
    r.controls_post = r.controls;
    if (bad) r.controls_post(6, 3) = 0.05;
    const std::string path = file(bad ? "bad_result.json" : "short_result.json");
    EXPECT_TRUE(save_result(path, r).ok());
    return path;
  }
  fs::path dir_;
};

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    for (int i = 0; i < 5 && std::getline(ls, cell, ','); ++i) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

roboclaw::Bytes from_hex(const std::string& h) {
  roboclaw::Bytes b;
  std::istringstream in(h);
  std::string byte;
  while (in >> byte) b.push_back(static_cast<std::uint8_t>(std::stoul(byte, nullptr, 16)));
  return b;
}

TEST_F(MotorsCli, DryRunOfThePuppyWalkLogsEveryPacketWithinTheLimits) {
  const CommandRun r = sinew("--headless play '" + kPuppyWalk + "' --dry-run --cycles 3 --log '" + file("packets.csv") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "dry run: puppy / walk, 240 steps")) << r.out;
  EXPECT_TRUE(has(r.out, "end of trajectory")) << r.out;
  auto spec = load_robot(kPuppy);
  ASSERT_TRUE(spec.ok());
  const auto motors = motors_from_robot(*spec);
  auto walk = load_result(kPuppyWalk);
  ASSERT_TRUE(walk.ok());
  int drives = 0, stops = 0;
  for (const auto& row : csv_rows(slurp(file("packets.csv")))) {
    ASSERT_EQ(row.size(), 5u);
    ASSERT_EQ(row[1], "sent");
    const roboclaw::Bytes p = from_hex(row[4]);
    ASSERT_GE(p.size(), 2u);
    if (p.size() > 2) {
      EXPECT_EQ(roboclaw::crc16(p.data(), p.size() - 2), (p[p.size() - 2] << 8) | p.back());
    }
    if (p[1] == roboclaw::kDutyBoth) ++stops;
    if (p[1] != roboclaw::kBufferedPositionBoth) continue;
    // the first cycle's packets carry u_post / r in counts, within one count
    const int step = drives / 4, controller = drives % 4;
    ++drives;
    for (int ch = 0; ch < 2; ++ch) {
      const MotorHardware& m = motors[controller * 2 + ch];
      const auto position = static_cast<std::int32_t>(roboclaw::get_u32(&p[2 + 16 * ch + 12]));
      const auto [lo, hi] = count_limits(m);
      EXPECT_GE(position, lo);
      EXPECT_LE(position, hi);
      EXPECT_LE(roboclaw::get_u32(&p[2 + 16 * ch + 4]), max_counts_per_second(m) + 1);
      if (step < 168) {
        const double u = walk->controls_post(step, controller * 2 + ch);
        EXPECT_LE(std::abs(position - u / m.spool_radius / (2 * M_PI) * m.counts_per_revolution), 1.0);
      }
    }
  }
  EXPECT_EQ(drives, 240 * 4);
  EXPECT_EQ(stops, 4);
}

TEST_F(MotorsCli, AMissingPortAndBadValuesAreReportedAndNothingIsSent) {
  CommandRun r = sinew("--headless play '" + kPuppyWalk + "' --port /dev/ttyDOESNOTEXIST9");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "/dev/ttyDOESNOTEXIST9")) << r.err;
  EXPECT_TRUE(has(r.err, "plugged in")) << r.err;
  r = sinew("--headless play '" + kPuppyWalk + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "--port")) << r.err;
  // a value beyond a motor's limits: refused before the port is even opened
  RoboclawEmulator emu(RoboclawEmulator::Options{{0x80, 0x81, 0x82, 0x83}, "emu", 20000});
  r = sinew("--headless play '" + short_result(true) + "' --port '" + emu.device() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(has(r.err, "front_right_backward")) << r.err;
  EXPECT_TRUE(has(r.err, "step 7 of 10")) << r.err;
  EXPECT_TRUE(has(r.err, "nothing sent")) << r.err;
  EXPECT_TRUE(emu.packets().empty());
}

TEST_F(MotorsCli, PlaysOnTheEmulatorAndListsTheControllers) {
  RoboclawEmulator emu(RoboclawEmulator::Options{{0x80, 0x81, 0x82, 0x83}, "USB Roboclaw 2x7a v4.1.34", 20000});
  CommandRun r = sinew("--headless motors --port '" + emu.device() + "' --robot '" + kPuppy + "' --reply-timeout 200");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "0x83  USB Roboclaw 2x7a v4.1.34")) << r.out;
  EXPECT_TRUE(has(r.out, "M2 hind_right_backward")) << r.out;
  EXPECT_TRUE(has(r.out, "4 of 4 controllers found")) << r.out;

  r = sinew("--headless play '" + short_result() + "' --cycles 1 --reply-timeout 200 --port '" + emu.device() + "' --log '" +
            file("packets.csv") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "steps sent: 6 of 6")) << r.out;
  EXPECT_TRUE(has(r.out, "tracking error")) << r.out;
  EXPECT_DOUBLE_EQ(emu.serial_timeout(0x82), 0.3);
  // the last set-point (the first cycle ends at 3.5 mm), reached once the emulated motor
  // has stopped (under load it may still be on its way when play returns)
  EXPECT_TRUE(testing::eventually([&] { return !emu.moving(0x80); }));
  EXPECT_NEAR(emu.encoder(0x80, 1), 0.0035 / 0.005 / (2 * M_PI) * 3576, 1.5);
  const std::string log = slurp(file("packets.csv"));
  EXPECT_TRUE(has(log, "received")) << log.substr(0, 400);
  EXPECT_TRUE(has(log, "STOP both motors")) << log.substr(0, 400);

  // the listing names a missing controller and fails
  RoboclawEmulator three(RoboclawEmulator::Options{{0x80, 0x81, 0x82}, "emu", 20000});
  r = sinew("--headless motors --port '" + three.device() + "' --robot '" + kPuppy + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(has(r.out, "0x83  not found")) << r.out;
}

// starts `sinew --headless play` on the Puppy walk in a child process and
// returns once set-points are arriving at the emulator
pid_t start_playing(const RoboclawEmulator& emu, const std::string& output) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(output.c_str(), "w", stdout) || !freopen(output.c_str(), "a", stderr)) _exit(126);
    execl(SINEW_BINARY, SINEW_BINARY, "--headless", "play", kPuppyWalk.c_str(), "--port", emu.device().c_str(),
          "--reply-timeout", "200", static_cast<char*>(nullptr));
    _exit(127);
  }
  auto drives = [&] {
    int n = 0;
    for (const auto& p : emu.packets()) n += p.command == roboclaw::kBufferedPositionBoth;
    return n;
  };
  EXPECT_TRUE(testing::eventually([&] { return drives() >= 20; }, 10s));
  return pid;
}

TEST_F(MotorsCli, CtrlCStopsEveryMotor) {
  RoboclawEmulator emu(RoboclawEmulator::Options{{0x80, 0x81, 0x82, 0x83}, "emu", 20000});
  const pid_t pid = start_playing(emu, file("ctrlc.txt"));
  ASSERT_GT(pid, 0);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string out = slurp(file("ctrlc.txt"));
  EXPECT_TRUE(has(out, "stopped by the user")) << out;
  auto stops = [&] {
    int n = 0;
    for (const auto& p : emu.packets()) n += p.command == roboclaw::kDutyBoth;
    return n;
  };
  EXPECT_TRUE(testing::eventually([&] { return stops() == 4; })) << stops();
  for (std::uint8_t a = 0x80; a <= 0x83; ++a) EXPECT_TRUE(testing::eventually([&] { return !emu.moving(a); }));
}

TEST_F(MotorsCli, WhenTheHostIsKilledTheControllersSerialTimeoutStopsTheMotors) {
  RoboclawEmulator emu(RoboclawEmulator::Options{{0x80, 0x81, 0x82, 0x83}, "emu", 20000});
  const pid_t pid = start_playing(emu, file("killed.txt"));
  ASSERT_GT(pid, 0);
  kill(pid, SIGKILL);  // no handler, no destructor: nothing more is sent
  int status = 0;
  waitpid(pid, &status, 0);
  const auto killed = std::chrono::steady_clock::now();
  EXPECT_TRUE(WIFSIGNALED(status));
  // the serial timeout set on connect (0.3 s) stops every controller's motors
  for (std::uint8_t a = 0x80; a <= 0x83; ++a)
    EXPECT_TRUE(testing::eventually([&] { return emu.serial_timeouts_fired(a) == 1 && !emu.moving(a); }));
  EXPECT_LT(std::chrono::steady_clock::now() - killed, 1s);
  for (const auto& p : emu.packets()) EXPECT_NE(p.command, roboclaw::kDutyBoth);  // no stop was ever sent
}

}  // namespace
}  // namespace sinew
