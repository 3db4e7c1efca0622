// The termios backend over a real pseudo-terminal: raw bytes both ways, clear
// errors for a missing device or a non-tty, and a vanished device detected on
// read, write and while waiting.
#include "motors/serial_port.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "emulator/roboclaw_emulator.hpp"
#include "motors/roboclaw_protocol.hpp"

namespace sinew {
namespace {

using namespace std::chrono_literals;

TEST(SerialPort, OpenErrorsNameTheDeviceAndWhatToTry) {
  auto missing = SerialPort::open("/dev/ttyDOESNOTEXIST9");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/dev/ttyDOESNOTEXIST9"), std::string::npos) << missing.error().message;
  EXPECT_NE(missing.error().message.find("plugged in"), std::string::npos) << missing.error().message;

  const std::string file = (std::filesystem::temp_directory_path() / ("sinew_not_a_tty_" + std::to_string(getpid()))).string();
  std::ofstream(file) << "x";
  auto not_tty = SerialPort::open(file);
  ASSERT_FALSE(not_tty.ok());
  EXPECT_NE(not_tty.error().message.find("not a serial device"), std::string::npos) << not_tty.error().message;
  std::filesystem::remove(file);

  testing::RoboclawEmulator emu;
  auto bad_baud = SerialPort::open(emu.device(), SerialOptions{12345});
  ASSERT_FALSE(bad_baud.ok());
  EXPECT_NE(bad_baud.error().message.find("12345"), std::string::npos);
}

TEST(SerialPort, RawBytesOverAPtyAndAVanishedDevice) {
  testing::RoboclawEmulator emu;
  auto port = SerialPort::open(emu.device(), SerialOptions{38400});
  ASSERT_TRUE(port.ok()) << port.error().message;
  SerialPort& p = **port;
  // a read (no CRC from the host) answered with data + CRC; bytes like 0x0A and 0x0D pass unchanged
  const auto req = roboclaw::read_command(0x80, roboclaw::kReadFirmwareVersion);
  ASSERT_TRUE(p.write(req.data(), req.size()).ok());
  std::uint8_t buf[64];
  std::size_t got = 0;
  const auto deadline = std::chrono::steady_clock::now() + 200ms;
  while (got < 29 && std::chrono::steady_clock::now() < deadline) {
    auto n = p.read(buf + got, sizeof buf - got, 50ms);
    ASSERT_TRUE(n.ok());
    got += *n;
  }
  ASSERT_EQ(got, 25u + 2 + 2);  // "USB Roboclaw 2x7a v4.1.34", LF, NUL, CRC
  auto fw = roboclaw::parse_firmware_reply(0x80, roboclaw::Bytes(buf, buf + got));
  ASSERT_TRUE(fw.ok()) << fw.error().message;
  EXPECT_EQ(*fw, "USB Roboclaw 2x7a v4.1.34");
  // nothing more: a read times out with 0 bytes
  auto none = p.read(buf, sizeof buf, 5ms);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(*none, 0u);
  EXPECT_TRUE(p.wait_alive(2ms));

  // unplugged: waiting notices at once, and reads and writes fail saying so
  emu.vanish();
  const auto t = std::chrono::steady_clock::now();
  EXPECT_FALSE(p.wait_alive(500ms));
  EXPECT_LT(std::chrono::steady_clock::now() - t, 100ms);
  EXPECT_TRUE(p.lost());
  auto w = p.write(req.data(), req.size());
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find("gone"), std::string::npos) << w.error().message;
  EXPECT_FALSE(p.read(buf, 1, 1ms).ok());
}

TEST(SerialPort, AVanishedDeviceFailsAReadInProgress) {
  testing::RoboclawEmulator emu;
  auto port = SerialPort::open(emu.device());
  ASSERT_TRUE(port.ok());
  std::thread unplug([&] {
    std::this_thread::sleep_for(20ms);
    emu.vanish();
  });
  std::uint8_t b[4];
  const auto t = std::chrono::steady_clock::now();
  auto r = (*port)->read(b, sizeof b, 2s);
  unplug.join();
  EXPECT_FALSE(r.ok());
  EXPECT_LT(std::chrono::steady_clock::now() - t, 500ms);
  EXPECT_TRUE((*port)->lost());
}

}  // namespace
}  // namespace sinew
