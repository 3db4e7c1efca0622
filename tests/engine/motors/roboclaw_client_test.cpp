// The client against the emulator on a pty: reads and writes, CRC checks,
// bounded retries on silence and on corrupted replies, the emulator's own
// protocol checks (bad CRC -> silence, 10 ms inter-byte timeout, other
// addresses ignored) and a stop-all that does not wait for anyone.
#include "motors/roboclaw_client.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "emulator/roboclaw_emulator.hpp"
#include "motor_test_util.hpp"

namespace sinew {
namespace {

using namespace std::chrono_literals;
using testing::RoboclawEmulator;

struct Line {
  explicit Line(std::vector<std::uint8_t> addresses = {0x80, 0x81})
      : emu(RoboclawEmulator::Options{addresses, "USB Roboclaw 2x7a v4.1.34", 20000}) {
    auto p = SerialPort::open(emu.device());
    EXPECT_TRUE(p.ok());
    port = std::move(*p);
  }
  RoboclawEmulator emu;
  std::unique_ptr<SerialPort> port;
};

TEST(RoboclawClient, ReadsAndWritesAreAnsweredLikeTheManualSays) {
  Line l;
  RoboclawClientOptions generous;
  generous.reply_timeout = 200ms;
  RoboclawClient c(*l.port, generous);
  std::vector<PacketLogEntry> log;
  c.set_logger([&](const PacketLogEntry& e) { log.push_back(e); });
  auto fw = c.read_firmware(0x81);
  ASSERT_TRUE(fw.ok()) << fw.error().message;
  EXPECT_EQ(*fw, "USB Roboclaw 2x7a v4.1.34");
  ASSERT_TRUE(c.set_serial_timeout(0x81, 0.3).ok());
  EXPECT_DOUBLE_EQ(l.emu.serial_timeout(0x81), 0.3);
  ASSERT_TRUE(c.set_encoder(0x81, 2, -1234).ok());
  auto enc = c.read_encoders(0x81);
  ASSERT_TRUE(enc.ok());
  EXPECT_EQ(enc->first, 0);
  EXPECT_EQ(enc->second, -1234);
  ASSERT_TRUE(c.reset_encoders(0x81).ok());
  EXPECT_EQ(l.emu.encoder(0x81, 2), 0);
  // the log has both directions with their meaning
  ASSERT_GE(log.size(), 8u);
  EXPECT_TRUE(log[0].sent);
  EXPECT_EQ(log[0].meaning, "controller 0x81: read firmware version");
  EXPECT_FALSE(log[1].sent);
  EXPECT_EQ(log[1].meaning, "firmware \"USB Roboclaw 2x7a v4.1.34\"");
  EXPECT_EQ(log[3].meaning, "ack");
  EXPECT_EQ(c.retries_used(), 0);
}

TEST(RoboclawClient, ASilentControllerFailsAfterBoundedRetries) {
  Line l;
  RoboclawClientOptions o;
  o.reply_timeout = 10ms;
  o.retries = 2;
  RoboclawClient c(*l.port, o);
  // no controller at 0x84: every attempt times out, the error names it and what to check
  const auto t = std::chrono::steady_clock::now();
  auto fw = c.read_firmware(0x84);
  const auto took = std::chrono::steady_clock::now() - t;
  ASSERT_FALSE(fw.ok());
  EXPECT_NE(fw.error().message.find("0x84"), std::string::npos) << fw.error().message;
  EXPECT_NE(fw.error().message.find("3 attempts"), std::string::npos) << fw.error().message;
  EXPECT_GE(took, 30ms);
  EXPECT_LT(took, 500ms);
  EXPECT_EQ(c.retries_used(), 2);
  l.emu.set_silent(true);
  EXPECT_FALSE(c.set_serial_timeout(0x80, 1.0).ok());
  // silent, not deaf: the write arrived (three times) and was applied
  EXPECT_TRUE(testing::eventually([&] { return l.emu.serial_timeout(0x80) == 1.0; }));
  l.emu.set_silent(false);
  RoboclawClientOptions generous;
  generous.reply_timeout = 200ms;
  EXPECT_TRUE(RoboclawClient(*l.port, generous).read_encoders(0x80).ok());
}

TEST(RoboclawClient, CorruptedRepliesAreRejected) {
  Line l;
  RoboclawClientOptions o;
  o.reply_timeout = 50ms;
  RoboclawClient c(*l.port, o);
  l.emu.set_corrupt_replies(true);
  auto enc = c.read_encoders(0x80);
  ASSERT_FALSE(enc.ok());
  EXPECT_NE(enc.error().message.find("bad CRC"), std::string::npos) << enc.error().message;
  EXPECT_FALSE(c.read_firmware(0x80).ok());
  EXPECT_FALSE(c.reset_encoders(0x80).ok());  // an ack that is not 0xFF
  l.emu.set_corrupt_replies(false);
  EXPECT_TRUE(c.read_encoders(0x80).ok());
}

TEST(RoboclawClient, TheEmulatorIgnoresBadCrcsAndSlowPackets) {
  Line l;
  std::uint8_t b[8];
  // a flipped CRC bit: no answer at all, nothing applied
  auto bad = roboclaw::set_serial_timeout(0x80, 2.0);
  bad.back() ^= 1;
  ASSERT_TRUE(l.port->write(bad.data(), bad.size()).ok());
  EXPECT_TRUE(testing::eventually([&] { return l.emu.bad_crc_packets() == 1; }));
  auto r = l.port->read(b, sizeof b, 30ms);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r, 0u);
  EXPECT_DOUBLE_EQ(l.emu.serial_timeout(0x80), 0.0);
  // 15 ms between two bytes of a packet (after the first two have arrived): discarded, no answer
  const auto good = roboclaw::set_serial_timeout(0x80, 2.0);
  const long before = l.emu.bytes_received();
  ASSERT_TRUE(l.port->write(good.data(), 2).ok());
  EXPECT_TRUE(testing::eventually([&] { return l.emu.bytes_received() == before + 2; }));
  std::this_thread::sleep_for(15ms);
  ASSERT_TRUE(l.port->write(good.data() + 2, good.size() - 2).ok());
  EXPECT_TRUE(testing::eventually([&] { return l.emu.timed_out_packets() >= 1; }));
  r = l.port->read(b, sizeof b, 30ms);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r, 0u);
  EXPECT_DOUBLE_EQ(l.emu.serial_timeout(0x80), 0.0);
  // and the line recovers: the same packet in one go is acknowledged
  RoboclawClientOptions generous;
  generous.reply_timeout = 200ms;
  RoboclawClient c(*l.port, generous);
  EXPECT_TRUE(c.set_serial_timeout(0x80, 2.0).ok());
  EXPECT_DOUBLE_EQ(l.emu.serial_timeout(0x80), 2.0);
}

TEST(RoboclawClient, StopAllDoesNotWaitForReplies) {
  Line l;
  RoboclawClientOptions generous;
  generous.reply_timeout = 200ms;
  RoboclawClient c(*l.port, generous);
  roboclaw::PositionCommand far{2000, 4000, 4000, 100000};
  ASSERT_TRUE(c.drive_both_to_position(0x80, far, far).ok());
  ASSERT_TRUE(c.drive_both_to_position(0x81, far, far).ok());
  std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(l.emu.moving(0x80));
  l.emu.set_silent(true);
  const auto t = std::chrono::steady_clock::now();
  EXPECT_TRUE(c.stop_all({0x80, 0x81}));
  EXPECT_LT(std::chrono::steady_clock::now() - t, 300ms);  // a write each and a 5 ms drain
  auto stops = [&] {
    int n = 0;
    for (const auto& p : l.emu.packets()) n += testing::is_stop_packet(p.bytes);
    return n;
  };
  EXPECT_TRUE(testing::eventually([&] { return stops() == 2; }));
  EXPECT_TRUE(testing::eventually([&] { return !l.emu.moving(0x80) && !l.emu.moving(0x81); }));
}

TEST(RoboclawClient, AVanishedDeviceFailsAtOnceWithoutRetries) {
  Line l;
  RoboclawClientOptions o;
  o.reply_timeout = 300ms;
  RoboclawClient c(*l.port, o);
  l.emu.vanish();
  const auto t = std::chrono::steady_clock::now();
  auto e = c.read_encoders(0x80);
  ASSERT_FALSE(e.ok());
  EXPECT_LT(std::chrono::steady_clock::now() - t, 250ms);  // less than one reply timeout: no waiting, no retries
  EXPECT_TRUE(c.line_lost());
  EXPECT_NE(e.error().message.find("gone"), std::string::npos) << e.error().message;
  EXPECT_FALSE(c.stop_all({0x80}));
}

}  // namespace
}  // namespace sinew
