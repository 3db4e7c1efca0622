#include "motors/playback.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

namespace sinew {
namespace {

using Clock = std::chrono::steady_clock;
using roboclaw::PositionCommand;

using roboclaw::hex_byte;

// speed and acceleration that take a motor `distance` counts in `time` seconds
// from rest (trapezoid: distance / v + v / a = time), within its limits
PositionCommand command_for(const MotorHardware& m, std::int32_t from, std::int32_t to, double time) {
  const double vmax = max_counts_per_second(m), amax = max_counts_per_second2(m);
  const double d = std::abs(static_cast<double>(to) - from);
  // cruise at twice the mean speed, at least 1% of the limit so a hold is firm
  double v = std::clamp(2 * d / time, 0.01 * vmax, vmax);
  const double left = time - d / v;
  double a = left > 1e-9 ? v / left : amax;
  a = std::clamp(a, 0.01 * amax, amax);
  PositionCommand c;
  c.speed = static_cast<std::uint32_t>(std::floor(v));
  c.acceleration = c.deceleration = static_cast<std::uint32_t>(std::floor(a));
  c.position = to;
  return c;
}

}  // namespace

std::vector<std::uint8_t> PlaybackPlan::addresses() const {
  std::vector<std::uint8_t> a;
  for (const auto& c : controllers) a.push_back(c.address);
  return a;
}

std::vector<ControllerSlots> controllers_of(const std::vector<MotorHardware>& motors) {
  std::map<std::uint8_t, ControllerSlots> by_address;
  for (size_t i = 0; i < motors.size(); ++i) {
    ControllerSlots& s = by_address[motors[i].address];
    s.address = motors[i].address;
    s.motor[motors[i].channel == 2 ? 1 : 0] = static_cast<int>(i);
  }
  std::vector<ControllerSlots> out;
  for (auto& [a, s] : by_address) out.push_back(s);
  return out;
}

double max_counts_per_second2(const MotorHardware& m) { return max_counts_per_second(m) / 0.005; }

Status check_command(const MotorHardware& m, const PositionCommand& c) {
  const auto [lo, hi] = count_limits(m);
  if (c.position < lo || c.position > hi)
    return Error::invalid("motor " + m.name + ": encoder target " + std::to_string(c.position) + " is outside [" +
                          std::to_string(lo) + ", " + std::to_string(hi) + "]");
  if (c.speed > std::ceil(max_counts_per_second(m)) || c.acceleration > std::ceil(max_counts_per_second2(m)) ||
      c.deceleration > std::ceil(max_counts_per_second2(m)))
    return Error::invalid("motor " + m.name + ": speed " + std::to_string(c.speed) + " or acceleration " +
                          std::to_string(c.acceleration) + " counts/s beyond its limit");
  return ok_status();
}

Result<PlaybackPlan> make_playback_plan(const MotorTrajectory& t, const std::vector<MotorHardware>& motors,
                                        const PlaybackPlanOptions& o) {
  const int K = static_cast<int>(t.controls.rows());
  if (!(t.dt > 0) || !std::isfinite(t.dt)) return Error::invalid("the trajectory's time step must be positive");
  if (K == 0) return Error::invalid("the trajectory has no steps");
  if (o.cycles < 1) return Error::invalid("--cycles must be at least 1, got " + std::to_string(o.cycles));
  if (motors.empty()) return Error::invalid("the robot has no motors");
  // trajectory column of every motor, by name
  std::vector<int> column(motors.size(), -1);
  for (size_t i = 0; i < motors.size(); ++i) {
    for (size_t c = 0; c < t.motor_names.size(); ++c)
      if (t.motor_names[c] == motors[i].name) column[i] = static_cast<int>(c);
    if (column[i] < 0 || column[i] >= t.controls.cols())
      return Error::invalid("motor " + motors[i].name + " has no controls in the trajectory (is it for another robot?)");
  }
  if (t.motor_names.size() != motors.size())
    return Error::invalid("the trajectory has " + std::to_string(t.motor_names.size()) + " motors, the robot " +
                          std::to_string(motors.size()));
  const auto slots = controllers_of(motors);
  for (size_t i = 0; i < motors.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (motors[i].address == motors[j].address && motors[i].channel == motors[j].channel)
        return Error::invalid("motors " + motors[j].name + " and " + motors[i].name + " are both on controller " +
                              hex_byte(motors[i].address) + " channel " + std::to_string(motors[i].channel));

  // the played rows: prep once, then the cycle; cycle 1 and 2 come from the
  // trajectory's own two cycles (u_post differs between them), later ones repeat the second
  std::vector<int> rows;
  const bool cyclic = t.cycle_steps > 0 && t.prep_steps >= 0 && t.prep_steps + 2 * t.cycle_steps == K;
  if (t.cycle_steps > 0 && !cyclic)
    return Error::invalid("the trajectory's phases (" + std::to_string(t.prep_steps) + " prep + 2 x " +
                          std::to_string(t.cycle_steps) + " cycle steps) do not match its " + std::to_string(K) + " steps");
  if (!cyclic) {
    for (int k = 0; k < K; ++k) rows.push_back(k);
  } else {
    for (int k = 0; k < t.prep_steps; ++k) rows.push_back(k);
    for (int c = 0; c < o.cycles; ++c) {
      const int first = t.prep_steps + (c == 0 ? 0 : t.cycle_steps);
      for (int k = 0; k < t.cycle_steps; ++k) rows.push_back(first + k);
    }
  }

  PlaybackPlan plan;
  plan.dt = t.dt;
  plan.motors = motors;
  plan.controllers = slots;
  const int N = static_cast<int>(rows.size());
  plan.commands.assign(N, std::vector<PositionCommand>(motors.size()));
  for (int s = 0; s < N; ++s) plan.source_step.push_back(rows[s] + 1);
  // every value first: counts within limits, speed within limits, from the assembly pose (u = 0)
  for (size_t i = 0; i < motors.size(); ++i) {
    const MotorHardware& m = motors[i];
    double u_prev = 0;
    std::int32_t prev = 0;
    for (int s = 0; s < N; ++s) {
      const double u = t.controls(rows[s], column[i]);
      const std::string where = "step " + std::to_string(s + 1) + " of " + std::to_string(N) + " (trajectory step " +
                                std::to_string(rows[s] + 1) + "): ";
      auto counts = contraction_to_counts(m, u, m.name);
      if (!counts) return Error::invalid(where + counts.error().message);
      if (Status sp = check_speed(m, u_prev, u, t.dt, m.name); !sp) return Error::invalid(where + sp.error().message);
      PositionCommand c = command_for(m, prev, *counts, o.reach_fraction * t.dt);
      if (Status ck = check_command(m, c); !ck) return Error::invalid(where + ck.error().message);
      plan.commands[s][i] = c;
      u_prev = u;
      prev = *counts;
    }
  }
  return plan;
}

Result<ControllerInfo> probe_controller(RoboclawClient& client, std::uint8_t address) {
  ControllerInfo info;
  info.address = address;
  auto fw = client.read_firmware(address);
  if (!fw) return fw.error();
  info.firmware = *fw;
  if (!client.options().dry_run) {
    auto enc = client.read_encoders(address);
    if (!enc) return enc.error();
    info.encoder[0] = enc->first;
    info.encoder[1] = enc->second;
  }
  return info;
}

Result<std::vector<ControllerInfo>> connect_controllers(RoboclawClient& client, const std::vector<std::uint8_t>& addresses,
                                                        const ConnectOptions& o) {
  std::vector<ControllerInfo> out;
  for (std::uint8_t a : addresses) {
    auto info = probe_controller(client, a);
    if (!info) return info.error();
    if (Status s = client.set_serial_timeout(a, o.serial_timeout); !s) return s.error();
    const auto preset = o.set_encoders.find(a);
    if (preset != o.set_encoders.end() || o.zero_encoders) {
      const std::int32_t want[2] = {preset != o.set_encoders.end() ? preset->second[0] : 0,
                                    preset != o.set_encoders.end() ? preset->second[1] : 0};
      if (preset != o.set_encoders.end()) {
        for (int ch = 1; ch <= 2; ++ch)
          if (Status s = client.set_encoder(a, ch, want[ch - 1]); !s) return s.error();
      } else if (Status s = client.reset_encoders(a); !s) {
        return s.error();
      }
      if (!client.options().dry_run) {
        auto enc = client.read_encoders(a);
        if (!enc) return enc.error();
        info->encoder[0] = enc->first;
        info->encoder[1] = enc->second;
        if (enc->first != want[0] || enc->second != want[1])
          return Error::io("controller " + hex_byte(a) + ": encoders read " + std::to_string(enc->first) + ", " +
                           std::to_string(enc->second) + " after setting them to " + std::to_string(want[0]) + ", " +
                           std::to_string(want[1]));
      } else {
        info->encoder[0] = want[0];
        info->encoder[1] = want[1];
      }
    }
    out.push_back(*info);
  }
  return out;
}

const char* stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::kFinished: return "end of trajectory";
    case StopReason::kUserStop: return "stopped by the user";
    case StopReason::kNoReply: return "a controller stopped answering";
    case StopReason::kDeviceLost: return "the serial device was lost";
  }
  return "?";
}

namespace {

// commands stop-all exactly once, whichever way play() returns
class StopGuard {
 public:
  StopGuard(RoboclawClient& c, std::vector<std::uint8_t> a, PlaybackReport& r) : c_(c), a_(std::move(a)), r_(r) {}
  ~StopGuard() { stop(); }
  void stop() {
    if (done_) return;
    done_ = true;
    r_.stop_written = c_.stop_all(a_);
    r_.stop_time = Clock::now();
  }

 private:
  RoboclawClient& c_;
  std::vector<std::uint8_t> a_;
  PlaybackReport& r_;
  bool done_ = false;
};

struct Accumulator {
  double max = 0, sum2 = 0;
  int n = 0;
  void add(double e) {
    max = std::max(max, std::abs(e));
    sum2 += e * e;
    ++n;
  }
};

}  // namespace

PlaybackReport play(RoboclawClient& client, const PlaybackPlan& plan, const std::atomic<bool>& stop,
                    const PlaybackOptions& o, const PlaybackProgress& progress) {
  PlaybackReport report;
  report.steps_planned = plan.steps();
  StopGuard guard(client, plan.addresses(), report);
  const size_t M = plan.motors.size();
  std::vector<Accumulator> acc(M);
  std::vector<std::int32_t> encoders(M, 0), previous(M, 0);  // previous set-point: the assembly pose
  std::vector<double> jitter, work;
  const bool read_back = o.read_encoders && !client.options().dry_run;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(plan.dt));

  // fault: classify by the line's state, record, stop
  auto fail = [&](const Error& e) {
    report.reason = client.line_lost() ? StopReason::kDeviceLost : StopReason::kNoReply;
    report.message = e.message;
    guard.stop();
  };
  // waits until `until`, watching the stop flag and the line; false when playback must end
  auto wait_until = [&](Clock::time_point until) {
    for (;;) {
      if (stop.load()) {
        report.reason = StopReason::kUserStop;
        report.message = "stopped on request";
        guard.stop();
        return false;
      }
      const auto now = Clock::now();
      if (!o.real_time || now >= until) return true;
      const auto slice = std::min<Clock::duration>(until - now, o.poll);
      if (!client.line().wait_alive(std::chrono::duration_cast<std::chrono::microseconds>(slice))) {
        fail(Error::io("serial port '" + client.line().name() + "' is gone: the controller was unplugged or lost power"));
        return false;
      }
    }
  };
  // encoders back: the error against the previous step's set-point (reached within one step)
  auto read_all = [&](bool record) -> bool {
    for (const ControllerSlots& c : plan.controllers) {
      auto e = client.read_encoders(c.address);
      if (!e) {
        fail(e.error());
        return false;
      }
      const std::int32_t v[2] = {e->first, e->second};
      for (int ch = 0; ch < 2; ++ch) {
        const int m = c.motor[ch];
        if (m < 0) continue;
        encoders[m] = v[ch];
        if (record) acc[m].add(static_cast<double>(v[ch]) - previous[m]);
      }
    }
    return true;
  };

  const auto t0 = Clock::now();
  auto last_sent = t0;
  bool running = true;
  for (int s = 0; s < plan.steps() && running; ++s) {
    const auto scheduled = t0 + s * period;
    if (!wait_until(scheduled)) {
      running = false;
      break;
    }
    const auto start = Clock::now();
    if (o.real_time) jitter.push_back(std::chrono::duration<double>(start - scheduled).count());
    // where the motors are at the start of the step: at the previous set-point, if they kept up
    if (read_back && !read_all(/*record=*/true)) break;
    // set-points: both channels in one command 67, a lone channel with 65/66
    for (const ControllerSlots& c : plan.controllers) {
      // a stop asked for mid-step does not wait for the step to finish
      if (stop.load()) {
        report.reason = StopReason::kUserStop;
        report.message = "stopped on request";
        guard.stop();
        running = false;
        break;
      }
      Status st = ok_status();
      if (c.motor[0] >= 0 && c.motor[1] >= 0) {
        st = client.drive_both_to_position(c.address, plan.commands[s][c.motor[0]], plan.commands[s][c.motor[1]]);
      } else {
        const int ch = c.motor[0] >= 0 ? 0 : 1;
        st = client.drive_to_position(c.address, ch + 1, plan.commands[s][c.motor[ch]]);
      }
      if (!st) {
        fail(st.error());
        running = false;
        break;
      }
    }
    if (!running) break;
    report.steps_sent = s + 1;
    last_sent = Clock::now();
    for (size_t m = 0; m < M; ++m) previous[m] = plan.commands[s][m].position;
    work.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    if (progress) progress(s, encoders);
  }
  if (running && report.steps_sent == plan.steps()) {
    // the last set-point is reached one step after it was sent (not after it was due: a late
    // loop still gives the motors their step): read it, then stop
    if (wait_until(std::max(t0 + plan.steps() * period, last_sent + period)) && (!read_back || read_all(true))) {
      report.reason = StopReason::kFinished;
      report.message = "played all " + std::to_string(plan.steps()) + " steps";
      guard.stop();
    }
  }
  guard.stop();

  if (read_back) {
    for (size_t m = 0; m < M; ++m) {
      TrackingError t;
      t.max_counts = acc[m].max;
      t.rms_counts = acc[m].n ? std::sqrt(acc[m].sum2 / acc[m].n) : 0;
      const double mm_per_count = 1e3 * 2 * M_PI * plan.motors[m].spool_radius / plan.motors[m].counts_per_revolution;
      t.max_mm = t.max_counts * mm_per_count;
      t.rms_mm = t.rms_counts * mm_per_count;
      report.tracking.push_back(t);
    }
  }
  if (!work.empty()) {
    double sum = 0;
    for (double w : work) sum += w;
    report.work_mean = sum / work.size();
    report.work_max = *std::max_element(work.begin(), work.end());
  }
  if (!jitter.empty()) {
    std::sort(jitter.begin(), jitter.end());
    report.jitter_median = jitter[jitter.size() / 2];
    report.jitter_p99 = jitter[std::min(jitter.size() - 1, static_cast<size_t>(0.99 * jitter.size()))];
    report.jitter_max = jitter.back();
  }
  return report;
}

}  // namespace sinew
