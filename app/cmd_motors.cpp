// sinew --headless motors --port DEVICE [--robot ROBOT.json] [--baud N]
// Lists the RoboClaw controllers found on the line: at the robot's addresses
// (or at all eight, 0x80-0x87, without --robot), with their firmware and
// encoder readings and the motors wired to them. It only reads: nothing moves.
// Exit codes: 0 every controller found, 1 some missing or the port failed, 2 bad arguments.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "motors/playback.hpp"
#include "spec/robot_spec.hpp"

namespace sinew::cli {
namespace {

constexpr const char* kName = "motors";

struct MotorsOptions {
  std::string port, robot;
  int baud = 0;
  int reply_timeout_ms = 20;
};

int run_motors(const MotorsOptions& o) {
  std::vector<MotorHardware> motors;
  std::vector<std::uint8_t> addresses;
  int baud = o.baud > 0 ? o.baud : SerialSpec{}.baud;
  std::string port = o.port;
  if (!o.robot.empty()) {
    auto spec = load_robot(o.robot);
    if (!spec) return report_error(kName, spec.error());
    motors = motors_from_robot(*spec);
    for (const auto& c : controllers_of(motors)) addresses.push_back(c.address);
    if (o.baud <= 0) baud = spec->serial.baud;
    if (port.empty()) port = spec->serial.port;
  } else {
    for (int a = 0x80; a <= 0x87; ++a) addresses.push_back(static_cast<std::uint8_t>(a));
  }
  if (port.empty()) return report_error(kName, "give the controllers' serial port with --port DEVICE", kExitBadInput);
  auto line = SerialPort::open(port, SerialOptions{baud});
  if (!line) return report_error(kName, line.error().message, kExitFailed);
  RoboclawClientOptions co;
  co.reply_timeout = std::chrono::milliseconds(o.reply_timeout_ms);
  RoboclawClient client(**line, co);
  std::printf("%s at %d baud: %s\n", port.c_str(), baud,
              o.robot.empty() ? "probing addresses 0x80-0x87" : ("the controllers of " + o.robot).c_str());
  int found = 0;
  for (std::uint8_t a : addresses) {
    auto info = probe_controller(client, a);
    std::string wired;
    for (const MotorHardware& m : motors)
      if (m.address == a) wired += (wired.empty() ? "  M" : ", M") + std::to_string(m.channel) + " " + m.name;
    if (!info) {
      if (client.line_lost()) return report_error(kName, info.error().message, kExitFailed);
      std::printf("0x%02X  not found%s\n", a, wired.empty() ? "" : (" (expected:" + wired + ")").c_str());
      continue;
    }
    ++found;
    std::printf("0x%02X  %-32s encoders M1 %d  M2 %d%s\n", a, info->firmware.c_str(), info->encoder[0],
                info->encoder[1], wired.c_str());
  }
  std::printf("%d of %zu controllers found\n", found, addresses.size());
  if (!o.robot.empty() && found < static_cast<int>(addresses.size()))
    return report_error(kName, "some of the robot's controllers did not answer: check their power, address "
                               "(Motion Studio, packet serial mode) and the wiring", kExitFailed);
  if (o.robot.empty() && found == 0)
    return report_error(kName, "no controller answered at 0x80-0x87: check power, packet serial mode and the baud rate",
                        kExitFailed);
  return kExitOk;
}

}  // namespace

std::function<int()> attach_motors(CLI::App& app) {
  auto o = std::make_shared<MotorsOptions>();
  app.add_option("--port", o->port, "serial device of the controllers, e.g. /dev/ttyACM0 (default: the robot file's)");
  app.add_option("--robot", o->robot, "robot file: probe its controllers and show its motors")->check(CLI::ExistingFile);
  app.add_option("--baud", o->baud, "baud rate (default 115200 or the robot file's; USB ignores it)")
      ->check(CLI::Range(1200, 4000000));
  app.add_option("--reply-timeout", o->reply_timeout_ms,
                 "milliseconds to wait for a controller's reply before a retry (default 20; 2 retries)")
      ->check(CLI::Range(1, 5000));
  return [o] { return run_motors(*o); };
}

}  // namespace sinew::cli
