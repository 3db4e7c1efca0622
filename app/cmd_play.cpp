// sinew --headless play RESULT.json --port DEVICE [--baud N] [--cycles N] [--dry-run]
//                                   [--log PACKETS.csv] [--robot ROBOT.json] [--use-u]
// Plays an optimization result on the robot's RoboClaw controllers: the prep
// phase once, then the cycle --cycles times, at the result's time step. Every
// set-point is checked against the motors' limits before the first packet;
// Ctrl-C, a controller that stops answering, a lost device and the end of the
// trajectory all command stop-all, and the controllers' serial timeout stops
// the motors if this process dies. Exit codes: 0 played to the end (or a dry
// run), 1 the hardware failed or the user stopped, 2 bad arguments or files.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "common/atomic_file.hpp"
#include "io/result_io.hpp"
#include "motors/playback.hpp"
#include "motors/result_trajectory.hpp"
#include "motors_cli.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::cli {
namespace {

constexpr const char* kName = "play";

struct PlayOptions {
  std::string result, port, log, robot;
  int baud = 0;
  int reply_timeout_ms = 20;  // 0: the robot file's
  int cycles = 2;
  bool dry_run = false, use_u = false;
};

// the robot a result was optimized for: --robot, else its recorded path (as
// written, then beside the result file)
Result<std::string> find_robot(const ResultRecord& r, const std::string& result_path, const std::string& given) {
  namespace fs = std::filesystem;
  if (!given.empty()) return given;
  if (r.robot_path.empty()) return Error::invalid("the result does not name its robot; give it with --robot ROBOT.json");
  const fs::path dir = fs::path(result_path).parent_path();
  for (const fs::path& p : {fs::path(r.robot_path), dir / r.robot_path, dir / fs::path(r.robot_path).filename()}) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return Error::invalid("the result's robot '" + r.robot_path + "' was not found (relative to here or to " +
                        (dir.empty() ? std::string(".") : dir.string()) + "); give it with --robot ROBOT.json");
}

int run_play(const PlayOptions& o) {
  auto result = load_result(o.result);
  if (!result) return report_error(kName, result.error());
  auto robot_path = find_robot(*result, o.result, o.robot);
  if (!robot_path) return report_error(kName, robot_path.error());
  auto spec = load_robot(*robot_path);
  if (!spec) return report_error(kName, spec.error());
  if (auto text = read_file(*robot_path); text && !result->robot_hash.empty() && fnv1a_hex(*text) != result->robot_hash)
    std::fprintf(stderr,
                 "sinew play: warning: %s is not byte for byte the file this result was optimized for "
                 "(its hash differs); the result's controls are played as they are\n",
                 robot_path->c_str());
  if (!o.dry_run && o.port.empty())
    return report_error(kName, "give the controllers' serial port with --port DEVICE (e.g. /dev/ttyACM0), or --dry-run",
                        kExitBadInput);
  if (!o.log.empty())
    if (auto st = check_output_file(o.log, "--log"); !st) return report_error(kName, st.error());

  // every set-point, checked before anything is opened or sent
  ResultTrajectoryOptions to;
  to.zero_slack = !o.use_u;
  auto trajectory = trajectory_from_result(*result, to);
  if (!trajectory) return report_error(kName, trajectory.error());
  if (trajectory->cycle_steps == 0 && o.cycles != 2)
    std::fprintf(stderr, "sinew play: warning: the result's gait settings have no prep_steps / cycle_steps, so it "
                         "plays once from start to end and --cycles is ignored\n");
  const std::vector<MotorHardware> motors = motors_from_robot(*spec);
  PlaybackPlanOptions po;
  po.cycles = o.cycles;
  auto plan = make_playback_plan(*trajectory, motors, po);
  if (!plan) return report_error(kName, plan.error());
  const int baud = o.baud > 0 ? o.baud : spec->serial.baud;
  std::printf("%s: %s / %s, %d steps of %.0f ms (%s, %d cycle%s), %zu motors on %zu controllers\n",
              o.dry_run ? "dry run" : "playing", spec->name.c_str(), result->gait_name.c_str(), plan->steps(),
              plan->dt * 1e3, o.use_u ? "u" : "u_post", o.cycles, o.cycles == 1 ? "" : "s", motors.size(),
              plan->controllers.size());
  print_line_budget(*plan, baud);

  // the line: a device, or the dry-run sink
  std::unique_ptr<SerialLine> line;
  if (o.dry_run) {
    line = std::make_unique<DryRunLine>();
  } else {
    std::printf("opening %s at %d baud\n", o.port.c_str(), baud);
    auto port = SerialPort::open(o.port, SerialOptions{baud});
    if (!port) return report_error(kName, port.error().message, kExitFailed);
    line = std::move(*port);
  }
  RoboclawClientOptions co;
  co.dry_run = o.dry_run;
  co.reply_timeout = std::chrono::milliseconds(o.reply_timeout_ms);
  RoboclawClient client(*line, co);
  std::vector<PacketLogEntry> log;
  const bool print_packets = o.dry_run && o.log.empty();
  client.set_logger([&](const PacketLogEntry& e) {
    if (!o.log.empty()) log.push_back(e);
    if (print_packets) std::printf("%s\n", packet_log_line(e).c_str());
  });
  auto write_log = [&] {
    if (o.log.empty()) return;
    if (auto st = write_file_atomic(o.log, packet_log_csv(log)); !st)
      std::fprintf(stderr, "sinew play: could not write the packet log: %s\n", st.error().message.c_str());
    else
      std::printf("wrote %s (%zu packets)\n", o.log.c_str(), log.size());
  };

  ConnectOptions connect;
  connect.serial_timeout = spec->serial.timeout;
  auto controllers = connect_controllers(client, plan->addresses(), connect);
  if (!controllers) {
    client.stop_all(plan->addresses());
    write_log();
    return report_error(kName, controllers.error().message, kExitFailed);
  }
  if (!o.dry_run)
    for (const ControllerInfo& c : *controllers)
      std::printf("controller 0x%02X: %s\n", c.address, c.firmware.c_str());

  // Ctrl-C and SIGTERM set a flag the loop checks every few milliseconds
  StopSignals signals;
  PlaybackOptions pb;
  pb.real_time = !o.dry_run;
  const PlaybackReport rep = play(client, *plan, signals.flag(), pb);
  write_log();
  print_playback_summary(rep, *plan);
  if (rep.reason == StopReason::kFinished) return kExitOk;
  return report_error(kName, rep.message, kExitFailed);
}

}  // namespace

std::function<int()> attach_play(CLI::App& app) {
  auto o = std::make_shared<PlayOptions>();
  app.add_option("result", o->result, "optimization result file (from 'optimize')")->required()->check(CLI::ExistingFile);
  app.add_option("--port", o->port, "serial device of the controllers, e.g. /dev/ttyACM0");
  app.add_option("--baud", o->baud, "baud rate (default: the robot file's serial.baud, 115200; USB ignores it)")
      ->check(CLI::Range(1200, 4000000));
  app.add_option("--reply-timeout", o->reply_timeout_ms,
                 "milliseconds to wait for a controller's reply before a retry (default 20; 2 retries)")
      ->check(CLI::Range(1, 5000));
  app.add_option("--cycles", o->cycles, "how many times to play the cyclic phase after the prep phase (default 2)")
      ->check(CLI::Range(1, 1000000));
  app.add_flag("--dry-run", o->dry_run, "send nothing: print every packet that would be sent (or write it with --log)");
  app.add_option("--log", o->log, "write every packet sent and reply received to this CSV file");
  app.add_option("--robot", o->robot, "robot file (default: the one the result names)")->check(CLI::ExistingFile);
  app.add_flag("--use-u", o->use_u, "play the optimizer's u instead of the zero-slack u_post");
  return [o] { return run_play(*o); };
}

}  // namespace sinew::cli
