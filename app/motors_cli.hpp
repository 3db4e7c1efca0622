#pragma once
// Pieces the motor commands (play, motors) share: a Ctrl-C / SIGTERM flag,
// the serial line budget of a step, and the end-of-playback summary.
#include <atomic>
#include <csignal>

#include "motors/playback.hpp"

namespace sinew::cli {

// while alive, SIGINT, SIGTERM and SIGHUP set flag() instead of killing the process
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  const std::atomic<bool>& flag() const;

 private:
  struct sigaction old_int_ {}, old_term_{}, old_hup_{};
};

// how much of a step the packets need at this baud rate (a warning when it is too much)
void print_line_budget(const PlaybackPlan& plan, int baud);
void print_playback_summary(const PlaybackReport& report, const PlaybackPlan& plan);

}  // namespace sinew::cli
