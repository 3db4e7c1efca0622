#include "motors_cli.hpp"

#include <cstdio>

namespace sinew::cli {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_stop_signal(int) { g_stop.store(true); }

}  // namespace

StopSignals::StopSignals() {
  g_stop.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
  sigaction(SIGHUP, &sa, &old_hup_);  // the terminal closed
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  sigaction(SIGHUP, &old_hup_, nullptr);
}

const std::atomic<bool>& StopSignals::flag() const { return g_stop; }

void print_line_budget(const PlaybackPlan& plan, int baud) {
  // per controller and step: command 67 (37 bytes) + ack, command 78 (2) + reply (10); 10 bits a byte
  const double bytes = 50.0 * plan.controllers.size();
  const double seconds = bytes * 10 / baud;
  std::printf("line: %.0f bytes a step, %.1f ms at %d baud of the %.0f ms step\n", bytes, seconds * 1e3, baud,
              plan.dt * 1e3);
  if (seconds > 0.6 * plan.dt)
    std::fprintf(stderr,
                 "sinew: warning: at %d baud the packets fill %.0f%% of each step; use a faster baud rate "
                 "(RoboClaw packet serial runs up to 460800) or USB\n",
                 baud, 100 * seconds / plan.dt);
}

void print_playback_summary(const PlaybackReport& r, const PlaybackPlan& plan) {
  std::printf("stopped: %s (%s)\n", stop_reason_name(r.reason), r.message.c_str());
  std::printf("steps sent: %d of %d; stop-all %s\n", r.steps_sent, r.steps_planned,
              r.stop_written ? "sent to every controller" : "could not be written (the controllers' serial timeout stops them)");
  if (!r.tracking.empty()) {
    std::printf("tracking error (encoder at each step's start against the previous set-point):\n");
    std::printf("  %-24s %10s %10s %9s %9s\n", "motor", "max [cnt]", "rms [cnt]", "max [mm]", "rms [mm]");
    for (size_t m = 0; m < r.tracking.size(); ++m) {
      const TrackingError& t = r.tracking[m];
      std::printf("  %-24s %10.0f %10.1f %9.3f %9.3f\n", plan.motors[m].name.c_str(), t.max_counts, t.rms_counts,
                  t.max_mm, t.rms_mm);
    }
  }
  if (r.jitter_max > 0)  // real-time runs only (not dry runs)
    std::printf("timing: step work mean %.2f ms, max %.2f ms; start jitter median %.3f ms, p99 %.3f ms, max %.3f ms\n",
                r.work_mean * 1e3, r.work_max * 1e3, r.jitter_median * 1e3, r.jitter_p99 * 1e3, r.jitter_max * 1e3);
}

}  // namespace sinew::cli
