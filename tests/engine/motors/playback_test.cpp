// Playback: the plan (counts within one count of u / r, phases, every value
// checked before any packet), connecting, real-time playback against the
// emulator, and stop-all on every way it can end.
#include "motors/playback.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "emulator/roboclaw_emulator.hpp"
#include "motor_test_util.hpp"

namespace sinew {
namespace {

using namespace std::chrono_literals;
using testing::four_motors;
using testing::RoboclawEmulator;
using testing::smooth_trajectory;

double exact_counts(const MotorHardware& m, double u) {
  return m.direction * u / m.spool_radius * m.counts_per_revolution / (2 * M_PI);
}

TEST(PlaybackPlan, SetPointsAreWithinOneCountOfUOverR) {
  const auto motors = four_motors();
  const MotorTrajectory t = smooth_trajectory(30);
  auto plan = make_playback_plan(t, motors);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  ASSERT_EQ(plan->steps(), 30);
  ASSERT_EQ(plan->controllers.size(), 2u);
  EXPECT_EQ(plan->controllers[1].address, 0x81);
  EXPECT_EQ(plan->controllers[1].motor[1], 3);
  for (int s = 0; s < 30; ++s)
    for (int m = 0; m < 4; ++m) {
      const auto& c = plan->commands[s][m];
      EXPECT_LE(std::abs(c.position - exact_counts(motors[m], t.controls(s, m))), 1.0);
      EXPECT_TRUE(check_command(motors[m], c).ok());
      EXPECT_GT(c.speed, 0u);
      // speed and acceleration reach the set-point from rest within 0.8 of a step
      const double prev = s ? plan->commands[s - 1][m].position : 0;
      const double d = std::abs(c.position - prev);
      EXPECT_LE(d / c.speed + static_cast<double>(c.speed) / c.acceleration, 0.8 * t.dt + 1e-3) << s << " " << m;
    }
}

TEST(PlaybackPlan, PrepOnceThenTheCycleAsOftenAsAsked) {
  MotorTrajectory t = smooth_trajectory(4 + 2 * 6);
  t.controls.setConstant(0.001);  // so the wrap from a cycle's end to its start is not a jump
  t.prep_steps = 4;
  t.cycle_steps = 6;
  PlaybackPlanOptions o;
  o.cycles = 5;
  auto plan = make_playback_plan(t, four_motors(), o);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  ASSERT_EQ(plan->steps(), 4 + 5 * 6);
  for (int s = 0; s < 13; ++s) EXPECT_EQ(plan->source_step[s], s + 1);
  // cycles 3.. repeat the trajectory's second cycle
  for (int s = 16; s < plan->steps(); ++s) EXPECT_EQ(plan->source_step[s], 11 + (s - 16) % 6);
  t.cycle_steps = 5;  // does not add up
  EXPECT_FALSE(make_playback_plan(t, four_motors()).ok());
}

TEST(PlaybackPlan, BadValuesStopWithMotorStepAndValue) {
  const auto motors = four_motors();
  struct Case {
    double value;
    const char* expect;
  } cases[] = {{std::nan(""), "not a number"},
               {std::numeric_limits<double>::infinity(), "not a number"},
               {0.031, "outside its limits"},
               {-0.0051, "outside its limits"}};
  for (const Case& c : cases) {
    MotorTrajectory t = smooth_trajectory(20);
    t.controls(12, 2) = c.value;
    auto plan = make_playback_plan(t, motors);
    ASSERT_FALSE(plan.ok());
    const std::string& m = plan.error().message;
    EXPECT_NE(m.find("step 13 of 20"), std::string::npos) << m;
    EXPECT_NE(m.find("motor2"), std::string::npos) << m;
    EXPECT_NE(m.find(c.expect), std::string::npos) << m;
    EXPECT_NE(m.find("nothing sent"), std::string::npos) << m;
  }
  // too fast: 10 mm in one 33 ms step is 0.3 m/s of cable
  MotorTrajectory t = smooth_trajectory(20);
  t.controls(5, 1) = t.controls(4, 1) + 0.01;
  auto plan = make_playback_plan(t, motors);
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().message.find("step 6 of 20"), std::string::npos) << plan.error().message;
  EXPECT_NE(plan.error().message.find("motor1"), std::string::npos) << plan.error().message;
  // the trajectory must be for these motors
  t = smooth_trajectory(20);
  t.motor_names[0] = "elbow";
  plan = make_playback_plan(t, motors);
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().message.find("motor0"), std::string::npos) << plan.error().message;
}

// a random trajectory: smooth, wild, NaN, infinities, huge values and jumps
MotorTrajectory random_trajectory(std::mt19937& rng, int steps) {
  MotorTrajectory t = smooth_trajectory(steps, 0.02);
  std::uniform_real_distribution<double> uni(0, 1);
  const double specials[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(), 1e300, -1e300, 0.0300001, -0.0050001, 2e9, 1e-320};
  const int kind = static_cast<int>(uni(rng) * 4);
  for (int k = 0; k < steps; ++k)
    for (int m = 0; m < 4; ++m) {
      if (kind == 1) t.controls(k, m) = -0.006 + 0.037 * uni(rng);              // jumps, sometimes out of range
      if (kind == 2 && uni(rng) < 0.02) t.controls(k, m) = specials[rng() % 9];  // a special now and then
      if (kind == 3) t.controls(k, m) *= 1 + 0.3 * uni(rng);                      // noisy, mostly fine
    }
  return t;
}

// every packet in a record carries values within the motors' limits
void expect_within_limits(const std::vector<MotorHardware>& motors, const std::vector<std::uint8_t>& p, int& checked) {
  for (const auto& sp : testing::decode_position_packet(p)) {
    const MotorHardware* m = nullptr;
    for (const auto& mm : motors)
      if (mm.address == sp.address && mm.channel == sp.channel) m = &mm;
    ASSERT_NE(m, nullptr);
    const auto [lo, hi] = count_limits(*m);
    EXPECT_GE(sp.command.position, lo);
    EXPECT_LE(sp.command.position, hi);
    EXPECT_LE(sp.command.speed, max_counts_per_second(*m) + 1);
    EXPECT_LE(sp.command.acceleration, max_counts_per_second2(*m) + 1);
    ++checked;
  }
}

TEST(Playback, NoPacketBeyondTheLimitsOverManyRandomTrajectories) {
  const auto motors = four_motors();
  std::mt19937 rng(11);
  int planned = 0, refused = 0, checked = 0;
  std::atomic<bool> stop{false};
  // dry-run sink: many trajectories
  for (int trial = 0; trial < 400; ++trial) {
    const MotorTrajectory t = random_trajectory(rng, 40);
    auto plan = make_playback_plan(t, motors);
    DryRunLine line;
    RoboclawClientOptions o;
    o.dry_run = true;
    RoboclawClient client(line, o);
    if (plan.ok()) {
      ++planned;
      PlaybackOptions po;
      po.real_time = false;
      const PlaybackReport r = play(client, *plan, stop, po);
      EXPECT_EQ(r.reason, StopReason::kFinished);
      EXPECT_EQ(r.steps_sent, 40);
    } else {
      ++refused;
      EXPECT_NE(plan.error().message.find("step "), std::string::npos);
    }
    for (const auto& p : line.packets()) expect_within_limits(motors, p.bytes, checked);
  }
  EXPECT_GT(planned, 50);
  EXPECT_GT(refused, 50);
  EXPECT_GT(checked, 50 * 40 * 4);

  // through the emulator: what arrives on the wire is within limits too
  RoboclawEmulator emu(RoboclawEmulator::Options{{0x80, 0x81}, "emu", 20000});
  auto port = SerialPort::open(emu.device());
  ASSERT_TRUE(port.ok());
  RoboclawClientOptions generous;
  generous.reply_timeout = 200ms;
  RoboclawClient client(**port, generous);
  int played = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const MotorTrajectory t = random_trajectory(rng, 15);
    auto plan = make_playback_plan(t, motors);
    if (!plan.ok()) continue;
    PlaybackOptions po;
    po.real_time = false;
    const PlaybackReport r = play(client, *plan, stop, po);
    EXPECT_EQ(r.reason, StopReason::kFinished) << r.message;
    ++played;
  }
  EXPECT_GT(played, 5);
  int on_wire = 0;
  for (const auto& p : emu.packets()) expect_within_limits(motors, p.bytes, on_wire);
  EXPECT_GE(on_wire, played * 15 * 4);
}

struct Rig {
  Rig() : emu(RoboclawEmulator::Options{{0x80, 0x81}, "USB Roboclaw 2x7a v4.1.34", 20000}) {
    auto p = SerialPort::open(emu.device());
    EXPECT_TRUE(p.ok());
    port = std::move(*p);
    RoboclawClientOptions o;
    o.reply_timeout = 50ms;  // generous: the suite runs on loaded machines; faults are injected, not timed
    o.retries = 2;
    client = std::make_unique<RoboclawClient>(*port, o);
  }
  int stop_packets() const {
    int n = 0;
    for (const auto& p : emu.packets()) n += testing::is_stop_packet(p.bytes);
    return n;
  }
  RoboclawEmulator emu;
  std::unique_ptr<SerialPort> port;
  std::unique_ptr<RoboclawClient> client;
};

TEST(Playback, ConnectReadsFirmwareSetsTheTimeoutAndZeroes) {
  Rig r;
  r.emu.set_encoder(0x81, 1, 555);
  ConnectOptions o;
  o.serial_timeout = 0.5;
  auto info = connect_controllers(*r.client, {0x80, 0x81}, o);
  ASSERT_TRUE(info.ok()) << info.error().message;
  ASSERT_EQ(info->size(), 2u);
  EXPECT_EQ((*info)[1].firmware, "USB Roboclaw 2x7a v4.1.34");
  EXPECT_DOUBLE_EQ(r.emu.serial_timeout(0x80), 0.5);
  EXPECT_DOUBLE_EQ(r.emu.serial_timeout(0x81), 0.5);
  EXPECT_EQ(r.emu.encoder(0x81, 1), 0);
  // or set to a known pose with commands 22/23
  o.set_encoders[0x81] = {-42, 4242};
  info = connect_controllers(*r.client, {0x80, 0x81}, o);
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(r.emu.encoder(0x81, 1), -42);
  EXPECT_EQ(r.emu.encoder(0x81, 2), 4242);
  EXPECT_EQ((*info)[1].encoder[1], 4242);
  EXPECT_EQ(r.emu.encoder(0x80, 2), 0);
  // a missing controller is named
  auto missing = connect_controllers(*r.client, {0x80, 0x82});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("0x82"), std::string::npos);
}

TEST(Playback, SendsTheSetPointsAndTheMotorsFollow) {
  Rig r;
  const auto motors = four_motors();
  ASSERT_TRUE(connect_controllers(*r.client, {0x80, 0x81}).ok());
  const MotorTrajectory t = smooth_trajectory(12);
  auto plan = make_playback_plan(t, motors);
  ASSERT_TRUE(plan.ok());
  std::atomic<bool> stop{false};
  int progress = 0;
  const PlaybackReport rep = play(*r.client, *plan, stop, {}, [&](int, const std::vector<std::int32_t>&) { ++progress; });
  EXPECT_EQ(rep.reason, StopReason::kFinished) << rep.message;
  EXPECT_EQ(rep.steps_sent, 12);
  EXPECT_EQ(progress, 12);
  EXPECT_TRUE(rep.stop_written);
  // what the controllers received: each step's set-point within one count of u / r
  std::vector<std::vector<std::int32_t>> received(4);
  for (const auto& p : r.emu.packets())
    for (const auto& sp : testing::decode_position_packet(p.bytes))
      received[(sp.address - 0x80) * 2 + sp.channel - 1].push_back(sp.command.position);
  for (int m = 0; m < 4; ++m) {
    ASSERT_EQ(received[m].size(), 12u);
    for (int k = 0; k < 12; ++k) EXPECT_LE(std::abs(received[m][k] - exact_counts(motors[m], t.controls(k, m))), 1.0);
    // and the motor got there: the emulated encoder ends at the last set-point. A loaded
    // machine can send the last steps late, back to back, with the stop right behind them:
    // then the motor is still on its way to the last set-point, within one step of it (steps
    // of up to 200 counts), and the bound of one count applies to a run that kept its time
    const int off = std::abs(r.emu.encoder(motors[m].address, motors[m].channel) - received[m].back());
    EXPECT_LE(off, 200) << "motor " << m;
    if (rep.jitter_max < 0.003 && rep.work_max < 0.003) {
      EXPECT_LE(off, 1) << "motor " << m << "; jitter max " << rep.jitter_max << ", work max " << rep.work_max;
    }
  }
  // tracking: each set-point reached within its step (steps of up to 200 counts). A loaded
  // machine can hold the loop up for longer than a step; then late steps go out back to back
  // and the motors lag, so the bound applies to a run that kept its time
  ASSERT_EQ(rep.tracking.size(), 4u);
  for (const auto& e : rep.tracking) {
    EXPECT_LE(e.rms_counts, e.max_counts);
    EXPECT_NEAR(e.max_mm, e.max_counts * 2 * M_PI * 5.0 / 3576, 1e-9);
    if (rep.jitter_max < 0.003 && rep.work_max < 0.003) {
      EXPECT_LE(e.rms_counts, 5.0) << "jitter max " << rep.jitter_max << ", work max " << rep.work_max;
    }
  }
  // end of trajectory: the last packets are the stops, one per controller
  const auto packets = r.emu.packets();
  ASSERT_GE(packets.size(), 2u);
  EXPECT_TRUE(testing::is_stop_packet(packets[packets.size() - 1].bytes));
  EXPECT_TRUE(testing::is_stop_packet(packets[packets.size() - 2].bytes));
  EXPECT_EQ(r.stop_packets(), 2);
  EXPECT_TRUE(testing::eventually([&] { return !r.emu.moving(0x80) && !r.emu.moving(0x81); }));
}

// plays a long trajectory and injects a fault after `after`; returns the report
PlaybackReport play_with_fault(Rig& r, const std::function<void()>& fault, std::atomic<bool>& stop,
                               std::chrono::milliseconds after = 100ms) {
  EXPECT_TRUE(connect_controllers(*r.client, {0x80, 0x81}).ok());
  auto plan = make_playback_plan(smooth_trajectory(300), four_motors());
  EXPECT_TRUE(plan.ok());
  std::thread injector([&] {
    std::this_thread::sleep_for(after);
    fault();
  });
  const auto t = std::chrono::steady_clock::now();
  PlaybackReport rep = play(*r.client, *plan, stop);
  injector.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t, 3s);  // 300 steps would be 10 s
  EXPECT_GT(rep.steps_sent, 0);
  EXPECT_LT(rep.steps_sent, 300);
  return rep;
}

TEST(Playback, StopsOnAUserStopFromAnotherThread) {
  Rig r;
  std::atomic<bool> stop{false};
  std::chrono::steady_clock::time_point asked;
  const PlaybackReport rep = play_with_fault(r, [&] {
    asked = std::chrono::steady_clock::now();
    stop = true;
  }, stop);
  EXPECT_EQ(rep.reason, StopReason::kUserStop);
  EXPECT_TRUE(rep.stop_written);
  EXPECT_TRUE(testing::eventually([&] { return r.stop_packets() == 2; }));
  EXPECT_LT(rep.stop_time - asked, 1s);  // ~1.4 ms median (sinew_bench --only motors); bounded loosely for loaded machines
  EXPECT_TRUE(testing::eventually([&] { return !r.emu.moving(0x80) && !r.emu.moving(0x81); }));
}

TEST(Playback, StopsWhenAControllerFallsSilent) {
  Rig r;
  std::atomic<bool> stop{false};
  const PlaybackReport rep = play_with_fault(r, [&] { r.emu.set_silent(true); }, stop);
  EXPECT_EQ(rep.reason, StopReason::kNoReply) << rep.message;
  EXPECT_NE(rep.message.find("no reply"), std::string::npos) << rep.message;
  // a silent controller still hears the stop
  EXPECT_TRUE(testing::eventually([&] { return r.stop_packets() == 2; })) << r.stop_packets();
  EXPECT_TRUE(testing::eventually([&] { return !r.emu.moving(0x80) && !r.emu.moving(0x81); }));
}

TEST(Playback, StopsOnBadCrcReplies) {
  Rig r;
  std::atomic<bool> stop{false};
  const PlaybackReport rep = play_with_fault(r, [&] { r.emu.set_corrupt_replies(true); }, stop);
  EXPECT_EQ(rep.reason, StopReason::kNoReply) << rep.message;
  EXPECT_TRUE(testing::eventually([&] { return r.stop_packets() == 2; })) << r.stop_packets();
}

TEST(Playback, StopsWhenTheDeviceVanishes) {
  Rig r;
  std::atomic<bool> stop{false};
  std::chrono::steady_clock::time_point gone;
  const PlaybackReport rep = play_with_fault(r, [&] { gone = r.emu.vanish(); }, stop);
  EXPECT_EQ(rep.reason, StopReason::kDeviceLost) << rep.message;
  EXPECT_NE(rep.message.find("gone"), std::string::npos) << rep.message;
  EXPECT_FALSE(rep.stop_written);  // nothing can be written any more: the controllers' serial timeout is the guard
  EXPECT_LT(rep.stop_time - gone, 1s);  // 0.03 ms median (sinew_bench --only motors)
}

TEST(Playback, TheControllersSerialTimeoutStopsTheMotorsWhenTheHostDies) {
  Rig r;
  ConnectOptions o;
  o.serial_timeout = 0.1;
  ASSERT_TRUE(connect_controllers(*r.client, {0x80, 0x81}, o).ok());
  // a long slow move (100 s), then the host says nothing more (as if it crashed)
  roboclaw::PositionCommand slow{500, 2000, 2000, 50000};
  const auto sent = std::chrono::steady_clock::now();
  ASSERT_TRUE(r.client->drive_both_to_position(0x80, slow, slow).ok());
  EXPECT_TRUE(r.emu.moving(0x80));  // acknowledged, so applied
  EXPECT_TRUE(testing::eventually([&] { return !r.emu.moving(0x80); }));
  EXPECT_GE(std::chrono::steady_clock::now() - sent, 100ms);
  EXPECT_EQ(r.emu.serial_timeouts_fired(0x80), 1);
  const std::int32_t held = r.emu.encoder(0x80, 1);
  EXPECT_GT(held, 0);
  EXPECT_LT(held, 5000);
}

}  // namespace
}  // namespace sinew
