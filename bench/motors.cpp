// sinew_bench --only motors: the motor driver's stop paths and real-time loop,
// measured with the real code over a pseudo-terminal against the RoboClaw
// emulator (tests/engine/motors/emulator):
//   - lost line: the device vanishes mid-playback -> stop-all commanded (report.stop_time)
//   - silent controller: it stops answering -> the first stop packet arrives at it
//   - user stop: request_stop -> the first stop packet arrives
//   - the Puppy walk at its real step (33 ms): per-step work, start jitter, tracking error
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "io/result_io.hpp"
#include "motors/playback.hpp"
#include "motors/result_trajectory.hpp"
#include "spec/robot_spec.hpp"

#ifdef SINEW_BENCH_HAS_EMULATOR
#include "emulator/roboclaw_emulator.hpp"
#endif

namespace sinew::bench {

#ifndef SINEW_BENCH_HAS_EMULATOR
bool run_motors_bench(const std::string&, bool) {
  std::printf("\n== motors: skipped (built without the test suite's RoboClaw emulator)\n");
  return true;
}
#else

namespace {

using Clock = std::chrono::steady_clock;
using testing::RoboclawEmulator;

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

struct Stats {
  double median = 0, max = 0, min = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.max = v.back();
  s.min = v.front();
  return s;
}

enum class Fault { kVanish, kSilent, kUserStop };

// one trial: play the plan, inject the fault after `after`, return the latency [ms] or -1
double trial(const PlaybackPlan& plan, Fault fault, std::chrono::milliseconds after, std::string& note) {
  RoboclawEmulator emu(RoboclawEmulator::Options{plan.addresses(), "USB Roboclaw 2x7a v4.1.34", 20000});
  auto port = SerialPort::open(emu.device());
  if (!port) {
    note = port.error().message;
    return -1;
  }
  RoboclawClient client(**port);  // the default timeouts and retries, as `play` uses them
  if (auto c = connect_controllers(client, plan.addresses()); !c) {
    note = c.error().message;
    return -1;
  }
  std::atomic<bool> stop{false};
  Clock::time_point injected;
  std::thread injector([&] {
    std::this_thread::sleep_for(after);
    switch (fault) {
      case Fault::kVanish: injected = emu.vanish(); break;
      case Fault::kSilent:
        injected = Clock::now();
        emu.set_silent(true);
        break;
      case Fault::kUserStop:
        injected = Clock::now();
        stop = true;
        break;
    }
  });
  const PlaybackReport rep = play(client, plan, stop);
  injector.join();
  if (rep.stop_time < injected) {  // stopped before the fault: a reply late beyond the retries (a loaded machine)
    note = std::string("spurious: ") + stop_reason_name(rep.reason) + " before the fault (" + rep.message + ")";
    return -2;
  }
  if (fault == Fault::kVanish) return ms(rep.stop_time - injected);
  // the first stop packet the controllers received after the fault
  for (const auto& p : emu.packets())
    if (p.at >= injected && p.command == roboclaw::kDutyBoth) return ms(p.at - injected);
  note = "no stop packet arrived";
  return -1;
}

}  // namespace

bool run_motors_bench(const std::string& robots_dir, bool quick) {
  std::printf("\n== motors: stop latency and the real-time loop (RoboClaw emulator on a pty)\n");
  auto spec = load_robot(robots_dir + "/puppy.json");
  auto result = load_result(robots_dir + "/puppy_walk_result.json");
  if (!spec || !result) {
    std::printf("  skipped: %s\n", (!spec ? spec.error() : result.error()).message.c_str());
    return false;
  }
  auto trajectory = trajectory_from_result(*result);
  if (!trajectory) {
    std::printf("  %s\n", trajectory.error().message.c_str());
    return false;
  }
  const auto motors = motors_from_robot(*spec);
  auto plan = make_playback_plan(*trajectory, motors);
  if (!plan) {
    std::printf("  %s\n", plan.error().message.c_str());
    return false;
  }
  const int trials = quick ? 5 : 20;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> when(100, 300);  // [ms]: different phases of the 33 ms step
  bool ok = true;
  const RoboclawClientOptions defaults;
  std::printf("  Puppy: %zu motors on %zu controllers; reply timeout %.0f ms, %d retries; %d trials each\n",
              motors.size(), plan->controllers.size(), defaults.reply_timeout.count() / 1e3, defaults.retries, trials);
  std::printf("  %-44s %9s %9s %9s\n", "fault -> stop-all", "median", "min", "max");
  const std::pair<Fault, const char*> faults[] = {
      {Fault::kVanish, "device vanishes -> stop-all commanded"},
      {Fault::kSilent, "controller silent -> stop packet arrives"},
      {Fault::kUserStop, "user stop -> stop packet arrives"}};
  for (const auto& [fault, name] : faults) {
    std::vector<double> lat;
    std::string note, spurious_note;
    int spurious = 0;
    for (int t = 0; t < trials && spurious <= trials; ++t) {
      const double l = trial(*plan, fault, std::chrono::milliseconds(when(rng)), note);
      if (l == -2) {  // not a measurement: count it and run the trial again
        ++spurious;
        spurious_note = note;
        note.clear();
        --t;
        continue;
      }
      if (l < 0) {
        ok = false;
        break;
      }
      lat.push_back(l);
    }
    const Stats s = stats(lat);
    if (!note.empty()) std::printf("  %-44s failed: %s\n", name, note.c_str());
    else std::printf("  %-44s %6.2f ms %6.2f ms %6.2f ms\n", name, s.median, s.min, s.max);
    if (spurious)
      std::printf("    %d trial(s) stopped before the fault and were rerun; last: %s\n", spurious, spurious_note.c_str());
  }

  // the whole walk (or its first 60 steps in a quick run) at the real step
  {
    RoboclawEmulator emu(RoboclawEmulator::Options{plan->addresses(), "USB Roboclaw 2x7a v4.1.34", 20000});
    auto port = SerialPort::open(emu.device());
    RoboclawClient client(**port);
    if (auto c = connect_controllers(client, plan->addresses()); !c) {
      std::printf("  connect failed: %s\n", c.error().message.c_str());
      return false;
    }
    PlaybackPlan p = *plan;
    if (quick) {
      p.commands.resize(60);
      p.source_step.resize(60);
    }
    std::atomic<bool> stop{false};
    const auto t0 = Clock::now();
    const PlaybackReport rep = play(client, p, stop);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("  Puppy walk, %d steps of %.0f ms: %s in %.2f s (planned %.2f s + one step)\n", rep.steps_sent,
                p.dt * 1e3, stop_reason_name(rep.reason), wall, p.steps() * p.dt);
    std::printf("    per step (8 set-points in 4 packets + 4 encoder reads): work mean %.2f ms, max %.2f ms\n",
                rep.work_mean * 1e3, rep.work_max * 1e3);
    std::printf("    step start jitter: median %.3f ms, p99 %.3f ms, max %.3f ms\n", rep.jitter_median * 1e3,
                rep.jitter_p99 * 1e3, rep.jitter_max * 1e3);
    double worst = 0, worst_mm = 0, rms = 0;
    for (const auto& t : rep.tracking) {
      worst = std::max(worst, t.max_counts);
      worst_mm = std::max(worst_mm, t.max_mm);
      rms = std::max(rms, t.rms_counts);
    }
    std::printf("    tracking (emulated motors): worst max %.0f counts (%.3f mm), worst RMS %.2f counts\n", worst,
                worst_mm, rms);
    if (rep.reason != StopReason::kFinished) ok = false;
  }
  return ok;
}

#endif

}  // namespace sinew::bench
