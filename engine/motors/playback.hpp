#pragma once
// Playing a motor trajectory on RoboClaw controllers:
//   1. make_playback_plan: contracted lengths -> encoder set-points with speed
//      and acceleration, prep phase once and the cycle repeated; EVERY value is
//      checked against its motor's limits here, before any packet exists
//   2. connect_controllers: firmware, serial timeout (command 14), encoders zeroed
//   3. play: a real-time loop at the trajectory's time step that sends the
//      set-points (both channels of a controller in one command 67), reads the
//      encoders back, and commands stop-all on every way out
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "motors/motor_map.hpp"
#include "motors/roboclaw_client.hpp"

namespace sinew {

// what to play: contracted lengths per step and the phase structure
struct MotorTrajectory {
  double dt = 0.033;                     // [s] time step
  std::vector<std::string> motor_names;  // column order of `controls`
  Eigen::MatrixXd controls;              // K by #motors [m]; row k-1 is the set-point of step k
  int prep_steps = 0;                    // rows played once first
  int cycle_steps = 0;                   // then one cycle: rows prep .. prep+cycle-1; 0 = no cycle structure
};

struct PlaybackPlanOptions {
  int cycles = 2;               // cycles after the prep phase (the result's own trajectory has 2)
  double reach_fraction = 0.8;  // each set-point is planned to be reached within this fraction of a step
};

// the controllers a robot uses: which motor sits on M1 and M2 (-1: none)
struct ControllerSlots {
  std::uint8_t address = 0x80;
  int motor[2] = {-1, -1};
};

struct PlaybackPlan {
  double dt = 0.033;
  std::vector<MotorHardware> motors;
  std::vector<ControllerSlots> controllers;  // by address
  std::vector<int> source_step;              // per played step: the trajectory's step (1-based)
  std::vector<std::vector<roboclaw::PositionCommand>> commands;  // [played step][motor]
  int steps() const { return static_cast<int>(commands.size()); }
  std::vector<std::uint8_t> addresses() const;
};

// the controllers (sorted by address) that drive these motors
std::vector<ControllerSlots> controllers_of(const std::vector<MotorHardware>& motors);

// an error names the motor, the step and the value; motors are matched by name
Result<PlaybackPlan> make_playback_plan(const MotorTrajectory& trajectory, const std::vector<MotorHardware>& motors,
                                        const PlaybackPlanOptions& options = {});

// a set-point the plan (or a jog) is about to send: within the motor's count,
// speed and acceleration limits; the last check before bytes are built
Status check_command(const MotorHardware& motor, const roboclaw::PositionCommand& c);
// the acceleration limit [counts/s^2]: full speed within 5 ms
double max_counts_per_second2(const MotorHardware& motor);

struct ControllerInfo {
  std::uint8_t address = 0x80;
  std::string firmware;
  std::int32_t encoder[2] = {0, 0};
};

struct ConnectOptions {
  double serial_timeout = 0.3;  // [s] command 14: the controller stops its motors when the host is silent this long
  bool zero_encoders = true;    // command 20: the robot is at its assembly pose (u = 0) now; false: keep the counts
  // per address: counts to set with commands 22/23 instead (the motors are at a known pose
  // other than the assembly pose, e.g. counts for a measured contracted length)
  std::map<std::uint8_t, std::array<std::int32_t, 2>> set_encoders;
};

// firmware and encoders of one controller, nothing written
Result<ControllerInfo> probe_controller(RoboclawClient& client, std::uint8_t address);
// every controller: probe, set the serial timeout, zero the encoders (then read them again)
Result<std::vector<ControllerInfo>> connect_controllers(RoboclawClient& client, const std::vector<std::uint8_t>& addresses,
                                                        const ConnectOptions& options = {});

enum class StopReason {
  kFinished,     // the trajectory ended
  kUserStop,     // request_stop / Ctrl-C / the editor's stop button
  kNoReply,      // a controller did not answer (or answered garbage) after the retries
  kDeviceLost,   // the serial device vanished
};
const char* stop_reason_name(StopReason r);

struct TrackingError {
  double max_counts = 0, rms_counts = 0;  // |encoder - set-point of the previous step|
  double max_mm = 0, rms_mm = 0;          // the same in contracted length
};

struct PlaybackReport {
  int steps_planned = 0, steps_sent = 0;
  StopReason reason = StopReason::kFinished;
  std::string message;                          // why it stopped, for the user
  bool stop_written = false;                    // stop-all reached the line for every controller
  std::chrono::steady_clock::time_point stop_time;  // when stop-all was written
  std::vector<TrackingError> tracking;          // per motor (empty in a dry run)
  // timing per step [s]: work (send + read back) and start - scheduled start
  double work_mean = 0, work_max = 0, jitter_median = 0, jitter_p99 = 0, jitter_max = 0;
};

struct PlaybackOptions {
  bool real_time = true;                       // false (dry runs): do not wait between steps
  bool read_encoders = true;                   // read back every step for the tracking error
  std::chrono::microseconds poll{2000};        // how often the wait between steps checks stop and the line
};

// called after each step: step index (0-based) and the encoder counts read per motor (if read)
using PlaybackProgress = std::function<void(int step, const std::vector<std::int32_t>& encoders)>;

// plays the plan; stop-all is commanded however it ends (a guard object in the loop)
PlaybackReport play(RoboclawClient& client, const PlaybackPlan& plan, const std::atomic<bool>& stop,
                    const PlaybackOptions& options = {}, const PlaybackProgress& progress = {});

}  // namespace sinew
