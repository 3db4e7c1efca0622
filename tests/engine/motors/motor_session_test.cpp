// MotorSession as the editor uses it: requests from the UI thread, snapshots
// back, a stop from any thread, and stop-all when it is destroyed mid-playback.
#include "motors/motor_session.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "emulator/roboclaw_emulator.hpp"
#include "motor_test_util.hpp"

namespace sinew {
namespace {

using namespace std::chrono_literals;
using testing::RoboclawEmulator;

int stops(const RoboclawEmulator& emu) {
  int n = 0;
  for (const auto& p : emu.packets()) n += testing::is_stop_packet(p.bytes);
  return n;
}

MotorSessionOptions fast_options() {
  MotorSessionOptions o;
  o.client.reply_timeout = 100ms;  // generous: the suite runs on loaded machines
  o.idle_poll = 20ms;
  return o;
}

TEST(MotorSession, ConnectJogPlayAndStopFromAnotherThread) {
  RoboclawEmulator emu(RoboclawEmulator::Options{{0x80, 0x81}, "USB Roboclaw 2x7a v4.1.34", 20000});
  MotorSession session(testing::four_motors(), fast_options());
  EXPECT_EQ(session.snapshot().state, MotorSnapshot::State::kDisconnected);
  session.connect(emu.device(), 115200);
  ASSERT_TRUE(session.wait_idle(2s));
  MotorSnapshot s = session.snapshot();
  ASSERT_EQ(s.state, MotorSnapshot::State::kIdle) << s.last_error;
  ASSERT_EQ(s.controllers.size(), 2u);
  EXPECT_EQ(s.controllers[0].firmware, "USB Roboclaw 2x7a v4.1.34");
  EXPECT_DOUBLE_EQ(emu.serial_timeout(0x81), 0.3);

  // jog motor 1 by 1 mm: 1 mm / 5 mm radius = 0.2 rad = 113.8 counts
  session.jog(1, 0.001);
  ASSERT_TRUE(session.wait_idle(2s));
  EXPECT_TRUE(testing::eventually([&] { return std::abs(emu.encoder(0x80, 2) - 113.8) < 1; })) << emu.encoder(0x80, 2);
  // the idle encoder polling publishes it
  EXPECT_TRUE(testing::eventually([&] { return std::abs(session.snapshot().encoders[1] - emu.encoder(0x80, 2)) <= 1; }));
  // a jog beyond the limits is refused with a message, and nothing moves
  session.jog(1, 0.05);
  ASSERT_TRUE(session.wait_idle(2s));
  EXPECT_NE(session.snapshot().last_error.find("outside its limits"), std::string::npos) << session.snapshot().last_error;
  EXPECT_EQ(session.snapshot().state, MotorSnapshot::State::kIdle);

  // play a long trajectory and stop it from another thread
  auto plan = make_playback_plan(testing::smooth_trajectory(300), session.motors());
  ASSERT_TRUE(plan.ok());
  session.play(*plan);
  std::this_thread::sleep_for(150ms);
  s = session.snapshot();
  EXPECT_EQ(s.state, MotorSnapshot::State::kPlaying);
  EXPECT_GT(s.step, 0);
  const int before = stops(emu);
  std::thread button([&] { session.request_stop(); });
  button.join();
  ASSERT_TRUE(session.wait_idle(2s));
  s = session.snapshot();
  ASSERT_TRUE(s.last_playback.has_value());
  EXPECT_EQ(s.last_playback->reason, StopReason::kUserStop);
  EXPECT_LT(s.last_playback->steps_sent, 300);
  EXPECT_EQ(s.state, MotorSnapshot::State::kIdle);
  EXPECT_TRUE(testing::eventually([&] { return stops(emu) - before >= 2; }));
  EXPECT_TRUE(testing::eventually([&] { return !emu.moving(0x80) && !emu.moving(0x81); }));
}

TEST(MotorSession, DestructionMidPlaybackStopsTheMotors) {
  RoboclawEmulator emu(RoboclawEmulator::Options{{0x80, 0x81}, "emu", 20000});
  {
    MotorSession session(testing::four_motors(), fast_options());
    session.connect(emu.device(), 115200);
    ASSERT_TRUE(session.wait_idle(2s));
    session.play(*make_playback_plan(testing::smooth_trajectory(300), session.motors()));
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(session.snapshot().state, MotorSnapshot::State::kPlaying);
  }  // destroyed while playing
  EXPECT_TRUE(testing::eventually([&] { return stops(emu) >= 2; }));
  EXPECT_TRUE(testing::eventually([&] { return !emu.moving(0x80) && !emu.moving(0x81); }));
}

TEST(MotorSession, ALostDeviceAndAMissingPortAreReported) {
  MotorSession session(testing::four_motors(), fast_options());
  session.connect("/dev/ttyDOESNOTEXIST9", 115200);
  ASSERT_TRUE(session.wait_idle(2s));
  EXPECT_EQ(session.snapshot().state, MotorSnapshot::State::kDisconnected);
  EXPECT_NE(session.snapshot().last_error.find("/dev/ttyDOESNOTEXIST9"), std::string::npos);

  RoboclawEmulator emu(RoboclawEmulator::Options{{0x80, 0x81}, "emu", 20000});
  session.connect(emu.device(), 115200);
  ASSERT_TRUE(session.wait_idle(2s));
  ASSERT_EQ(session.snapshot().state, MotorSnapshot::State::kIdle);
  emu.vanish();
  // the idle encoder polling notices
  const auto t = std::chrono::steady_clock::now();
  while (session.snapshot().state == MotorSnapshot::State::kIdle && std::chrono::steady_clock::now() - t < 1s)
    std::this_thread::sleep_for(5ms);
  EXPECT_EQ(session.snapshot().state, MotorSnapshot::State::kFailed);
  EXPECT_NE(session.snapshot().last_error.find("gone"), std::string::npos) << session.snapshot().last_error;
}

TEST(MotorSession, DryRunPlaysWithoutADevice) {
  std::vector<PacketLogEntry> log;
  std::mutex m;
  MotorSessionOptions o = fast_options();
  o.playback.real_time = false;
  o.packet_logger = [&](const PacketLogEntry& e) {
    std::lock_guard<std::mutex> lock(m);
    log.push_back(e);
  };
  MotorSession session(testing::four_motors(), o);
  session.connect("", 0, /*dry_run=*/true);
  session.play(*make_playback_plan(testing::smooth_trajectory(20), session.motors()));
  ASSERT_TRUE(session.wait_idle(2s));
  const MotorSnapshot s = session.snapshot();
  ASSERT_TRUE(s.last_playback.has_value()) << s.last_error;
  EXPECT_EQ(s.last_playback->reason, StopReason::kFinished);
  EXPECT_EQ(s.port, "dry run");
  std::lock_guard<std::mutex> lock(m);
  int drives = 0;
  for (const auto& e : log) drives += e.command == roboclaw::kBufferedPositionBoth;
  EXPECT_EQ(drives, 2 * 20);
}

}  // namespace
}  // namespace sinew
