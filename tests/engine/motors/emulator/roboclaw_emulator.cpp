#include "roboclaw_emulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "motors/roboclaw_protocol.hpp"

namespace sinew::testing {
namespace {

using roboclaw::Bytes;

void make_raw(int fd) {
  termios t{};
  tcgetattr(fd, &t);
  cfmakeraw(&t);
  tcsetattr(fd, TCSANOW, &t);
}

std::int32_t s32(const std::uint8_t* p) { return static_cast<std::int32_t>(roboclaw::get_u32(p)); }

}  // namespace

RoboclawEmulator::RoboclawEmulator(Options options) : options_(std::move(options)) {
  char name[256] = {};
  if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
  device_ = name;
  make_raw(master_);
  make_raw(slave_);
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  const auto now = Clock::now();
  for (std::uint8_t a : options_.addresses) controllers_[a].last_valid = now;
  last_byte_ = last_advance_ = now;
  thread_ = std::thread([this] { run(); });
}

RoboclawEmulator::~RoboclawEmulator() {
  quit_ = true;
  thread_.join();
  if (master_ >= 0) close(master_);
  if (slave_ >= 0) close(slave_);
}

RoboclawEmulator::Clock::time_point RoboclawEmulator::vanish() {
  vanish_ = true;
  while (!vanished_) std::this_thread::sleep_for(std::chrono::microseconds(50));
  return vanished_at_;
}

std::vector<RoboclawEmulator::Packet> RoboclawEmulator::packets() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return packets_;
}
int RoboclawEmulator::bad_crc_packets() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bad_crc_;
}
int RoboclawEmulator::timed_out_packets() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return timed_out_;
}
long RoboclawEmulator::bytes_received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}
std::int32_t RoboclawEmulator::encoder(std::uint8_t address, int channel) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<std::int32_t>(std::lround(controllers_.at(address).ch[channel - 1].position));
}
bool RoboclawEmulator::moving(std::uint8_t address) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Channel& c : controllers_.at(address).ch) {
    if (std::abs(c.velocity) > 0 || c.duty != 0) return true;
    if (c.position_mode && std::abs(c.target - c.position) > 0.5) return true;
  }
  return false;
}
double RoboclawEmulator::serial_timeout(std::uint8_t address) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return controllers_.at(address).timeout;
}
int RoboclawEmulator::serial_timeouts_fired(std::uint8_t address) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return controllers_.at(address).timeouts_fired;
}
void RoboclawEmulator::set_encoder(std::uint8_t address, int channel, std::int32_t count) {
  std::lock_guard<std::mutex> lock(mutex_);
  Channel& c = controllers_.at(address).ch[channel - 1];
  c.position = c.target = count;
}

void RoboclawEmulator::run() {
  std::uint8_t buf[256];
  while (!quit_) {
    if (vanish_ && !vanished_) {
      // an unplugged device: both ends of our side go away (the time is taken first: the
      // host may notice before close() returns here)
      vanished_at_ = Clock::now();
      close(master_);
      close(slave_);
      master_ = slave_ = -1;
      vanished_ = true;
    }
    if (vanished_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    pollfd p{master_, POLLIN, 0};
    ::poll(&p, 1, 1);
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    advance(now);
    if (!(p.revents & POLLIN)) continue;
    const ssize_t n = ::read(master_, buf, sizeof buf);
    for (ssize_t i = 0; i < n; ++i) {
      const auto t = Clock::now();
      // more than 10 ms between two bytes of a packet: the partial packet is discarded
      if (!buffer_.empty() && t - last_byte_ > std::chrono::milliseconds(10)) {
        buffer_.clear();
        ++timed_out_;
      }
      last_byte_ = t;
      ++bytes_;
      buffer_.push_back(buf[i]);
      while (parse(t)) {
      }
    }
  }
}

bool RoboclawEmulator::parse(Clock::time_point now) {
  if (buffer_.empty()) return false;
  // not one of ours (or garbage): skip the byte, like a controller ignoring another's packet
  if (!controllers_.count(buffer_[0])) {
    buffer_.erase(buffer_.begin());
    return true;
  }
  if (buffer_.size() < 2) return false;
  const std::uint8_t command = buffer_[1];
  if (roboclaw::is_read_command(command)) {
    const Bytes packet(buffer_.begin(), buffer_.begin() + 2);
    buffer_.erase(buffer_.begin(), buffer_.begin() + 2);
    handle(packet, now);
    return true;
  }
  const auto data = roboclaw::write_data_size(command);
  if (!data) {  // a command this emulator does not know: no answer, drop what we have
    buffer_.clear();
    return false;
  }
  const std::size_t size = 2 + *data + 2;
  if (buffer_.size() < size) return false;
  const Bytes packet(buffer_.begin(), buffer_.begin() + size);
  buffer_.erase(buffer_.begin(), buffer_.begin() + size);
  const std::uint16_t crc = roboclaw::crc16(packet.data(), size - 2);
  if (crc != ((packet[size - 2] << 8) | packet[size - 1])) {
    ++bad_crc_;  // an invalid packet gets no answer at all
    return true;
  }
  handle(packet, now);
  return true;
}

void RoboclawEmulator::advance(Clock::time_point now) {
  double dt_total = std::chrono::duration<double>(now - last_advance_).count();
  last_advance_ = now;
  for (auto& [address, c] : controllers_) {
    // serial timeout: no valid packet for longer than the timeout stops both motors
    if (c.timeout > 0 && !c.stopped_by_timeout &&
        std::chrono::duration<double>(now - c.last_valid).count() > c.timeout) {
      for (Channel& ch : c.ch) {
        ch.velocity = 0;
        ch.duty = 0;
        ch.position_mode = false;
      }
      c.stopped_by_timeout = true;
      ++c.timeouts_fired;
    }
  }
  // integrate in sub-steps of at most 0.5 ms
  while (dt_total > 0) {
    const double dt = std::min(dt_total, 0.0005);
    dt_total -= dt;
    for (auto& [address, c] : controllers_) {
      for (Channel& ch : c.ch) {
        if (!ch.position_mode) {
          ch.velocity = ch.duty * options_.duty_speed;
          ch.position += ch.velocity * dt;
          continue;
        }
        const double dist = ch.target - ch.position;
        if (dist == 0 && ch.velocity == 0) continue;
        // trapezoid towards the target: cruise at speed, brake with decel to arrive at rest
        const double dir = dist > 0 ? 1 : -1;
        const double want = dir * std::min(ch.speed, std::sqrt(2 * ch.decel * std::abs(dist)));
        const double limit = (std::abs(want) > std::abs(ch.velocity) ? ch.accel : ch.decel) * dt;
        ch.velocity += std::clamp(want - ch.velocity, -limit, limit);
        const double step = ch.velocity * dt;
        if ((dist > 0 && step >= dist) || (dist < 0 && step <= dist) || std::abs(dist) < 1e-6) {
          ch.position = ch.target;
          ch.velocity = 0;
        } else {
          ch.position += step;
        }
      }
    }
  }
}

void RoboclawEmulator::reply(Bytes bytes, std::uint8_t address, std::uint8_t command, bool with_crc) {
  if (silent_) return;
  if (with_crc) {
    Bytes all{address, command};
    all.insert(all.end(), bytes.begin(), bytes.end());
    const std::uint16_t c = roboclaw::crc16(all);
    bytes.push_back(static_cast<std::uint8_t>(c >> 8));
    bytes.push_back(static_cast<std::uint8_t>(c & 0xFF));
  }
  if (corrupt_) bytes.back() ^= 0x5A;
  ssize_t done = 0;
  while (done < static_cast<ssize_t>(bytes.size())) {
    const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (n <= 0) return;
    done += n;
  }
}

void RoboclawEmulator::handle(const Bytes& p, Clock::time_point now) {
  const std::uint8_t a = p[0], command = p[1];
  Controller& c = controllers_.at(a);
  c.last_valid = now;
  c.stopped_by_timeout = false;
  packets_.push_back({now, a, command, p});
  auto position_command = [&](Channel& ch, const std::uint8_t* d) {
    // accel, speed, deccel, position (manual, commands 65-67); the buffer flag is always "replace" here
    ch.position_mode = true;
    ch.duty = 0;
    ch.accel = roboclaw::get_u32(d);
    ch.speed = roboclaw::get_u32(d + 4);
    ch.decel = roboclaw::get_u32(d + 8);
    ch.target = s32(d + 12);
  };
  Bytes data;
  switch (command) {
    case roboclaw::kReadFirmwareVersion:
      data.assign(options_.firmware.begin(), options_.firmware.end());
      data.push_back('\n');
      data.push_back(0);
      return reply(data, a, command, true);
    case roboclaw::kReadEncoderM1:
    case roboclaw::kReadEncoderM2: {
      const Channel& ch = c.ch[command == roboclaw::kReadEncoderM1 ? 0 : 1];
      roboclaw::put_u32(data, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(ch.position))));
      data.push_back(ch.velocity < 0 ? 0x02 : 0x00);  // status: bit 1 = direction backwards
      return reply(data, a, command, true);
    }
    case roboclaw::kReadBothEncoders:
      for (const Channel& ch : c.ch)
        roboclaw::put_u32(data, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(ch.position))));
      return reply(data, a, command, true);
    case roboclaw::kSetSerialTimeout:
      c.timeout = p[2] / 10.0;
      break;
    case roboclaw::kResetEncoders:
      for (Channel& ch : c.ch) ch.position = ch.target = 0;
      break;
    case roboclaw::kSetEncoderM1:
    case roboclaw::kSetEncoderM2: {
      Channel& ch = c.ch[command == roboclaw::kSetEncoderM1 ? 0 : 1];
      ch.position = ch.target = s32(&p[2]);
      break;
    }
    case roboclaw::kDutyBoth:
      for (int i = 0; i < 2; ++i) {
        Channel& ch = c.ch[i];
        ch.position_mode = false;
        ch.duty = static_cast<std::int16_t>((p[2 + 2 * i] << 8) | p[3 + 2 * i]) / 32767.0;
        ch.velocity = ch.duty * options_.duty_speed;
      }
      break;
    case roboclaw::kBufferedPositionM1:
    case roboclaw::kBufferedPositionM2:
      position_command(c.ch[command == roboclaw::kBufferedPositionM1 ? 0 : 1], &p[2]);
      break;
    case roboclaw::kBufferedPositionBoth:
      position_command(c.ch[0], &p[2]);
      position_command(c.ch[1], &p[18]);
      break;
    default:
      return;
  }
  reply({0xFF}, a, command, false);
}

}  // namespace sinew::testing
