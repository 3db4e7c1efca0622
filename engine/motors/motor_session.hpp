#pragma once
// MotorSession: the motors as the editor sees them. It owns the serial line,
// the RoboClaw client and one worker thread; the UI thread posts requests
// (connect, jog, play, stop, disconnect) and reads snapshots, and nothing else
// is shared. request_stop() is safe from any thread (a stop button, a key, a
// signal-watching thread) and stops every motor within a few milliseconds;
// the destructor stops the motors and joins the worker.
//
//   MotorSession session(motors_from_robot(spec));
//   session.connect("/dev/ttyACM0", 115200);
//   session.play(*make_playback_plan(*trajectory_from_result(result), session.motors()));
//   ... each frame: MotorSnapshot s = session.snapshot(); ...
//   session.request_stop();
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "motors/playback.hpp"

namespace sinew {

struct MotorSnapshot {
  enum class State { kDisconnected, kConnecting, kIdle, kJogging, kPlaying, kFailed };
  State state = State::kDisconnected;
  std::string port;                          // device, or "dry run"
  std::vector<ControllerInfo> controllers;   // firmware of each controller found
  std::vector<std::int32_t> encoders;        // per motor, latest reading
  int step = 0, steps = 0;                   // playback progress (0-based step being played)
  std::optional<PlaybackReport> last_playback;  // the last finished playback: why it stopped, tracking error
  std::string last_error;                    // the last failure, for the user; empty if none
  std::uint64_t updates = 0;                 // increases with every change
};

struct MotorSessionOptions {
  ConnectOptions connect;
  RoboclawClientOptions client;
  PlaybackOptions playback;
  std::chrono::milliseconds idle_poll{100};  // encoder reads while idle (they also keep the serial timeout from firing)
  std::function<void(const PacketLogEntry&)> packet_logger;  // called on the worker thread
};

class MotorSession {
 public:
  explicit MotorSession(std::vector<MotorHardware> motors, MotorSessionOptions options = {});
  ~MotorSession();
  MotorSession(const MotorSession&) = delete;
  MotorSession& operator=(const MotorSession&) = delete;

  // requests, applied in order by the worker; each returns at once
  void connect(const std::string& port, int baud, bool dry_run = false);
  void disconnect();
  void jog(int motor, double delta_contraction);  // [m] relative move of one motor, within its limits
  void play(PlaybackPlan plan);
  // stops every motor now: aborts playback and drops requests not yet applied
  void request_stop();

  MotorSnapshot snapshot() const;
  const std::vector<MotorHardware>& motors() const { return motors_; }
  // blocks until no request is pending and no playback runs, or the timeout passes (tests, headless use)
  bool wait_idle(std::chrono::milliseconds timeout) const;

 private:
  struct Request;
  void worker();
  void apply(const Request& r);
  void publish(const std::function<void(MotorSnapshot&)>& edit);

  const std::vector<MotorHardware> motors_;
  const MotorSessionOptions options_;
  // worker-only state
  std::unique_ptr<SerialLine> line_;
  std::unique_ptr<RoboclawClient> client_;
  // shared under mutex_: the request queue and the snapshot
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::deque<std::shared_ptr<Request>> queue_;
  std::uint64_t next_seq_ = 1, stop_seq_ = 0;
  bool busy_ = false, quit_ = false;
  MotorSnapshot snapshot_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace sinew
