#include "motors/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

namespace sinew {
namespace {

// termios speed constant for a baud rate; B0 for a rate termios does not know
speed_t speed_for(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
    case 4000000: return B4000000;
    default: return B0;
  }
}

// errors that mean the device itself is gone (USB unplugged, pty closed)
bool gone(int e) { return e == EIO || e == ENXIO || e == ENODEV || e == EBADF; }

}  // namespace

Result<std::unique_ptr<SerialPort>> SerialPort::open(const std::string& device, const SerialOptions& options) {
  const speed_t speed = speed_for(options.baud);
  if (speed == B0)
    return Error::invalid("baud rate " + std::to_string(options.baud) +
                          " is not a standard rate; use 38400, 57600, 115200, 230400 or 460800 (RoboClaw packet serial)");
  // non-blocking so open does not wait for a carrier; reads wait in poll()
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    std::string hint;
    if (e == ENOENT)
      hint = "no such device: is the controller plugged in? (RoboClaws show up as /dev/ttyACM*; try 'ls /dev/ttyACM*')";
    else if (e == EACCES || e == EPERM)
      hint = "permission denied: add yourself to the 'dialout' group (sudo usermod -aG dialout $USER, then log in again)";
    else if (e == EBUSY)
      hint = "the device is busy: is another program (a terminal, Motion Studio) using it?";
    else
      hint = "check the device name and that the controller is powered";
    return Error::io("cannot open serial port '" + device + "': " + std::strerror(e) + "; " + hint);
  }
  if (!isatty(fd)) {
    ::close(fd);
    return Error::io("'" + device + "' is not a serial device (not a terminal); give the controller's port, e.g. /dev/ttyACM0");
  }
  termios t{};
  if (tcgetattr(fd, &t) != 0) {
    const int e = errno;
    ::close(fd);
    return Error::io("cannot read the settings of serial port '" + device + "': " + std::strerror(e));
  }
  // raw 8N1: no echo, no line editing, no CR/LF rewriting, no flow control
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (tcsetattr(fd, TCSANOW, &t) != 0) {
    const int e = errno;
    ::close(fd);
    return Error::io("cannot configure serial port '" + device + "' (raw, " + std::to_string(options.baud) +
                     " baud): " + std::strerror(e));
  }
  tcflush(fd, TCIOFLUSH);
  return std::unique_ptr<SerialPort>(new SerialPort(fd, device));
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

Error SerialPort::vanished(const std::string& what) {
  lost_ = true;
  return Error::io("serial port '" + device_ + "' is gone (" + what +
                   "): the controller was unplugged or lost power; check the cable and reconnect");
}

Status SerialPort::write(const std::uint8_t* data, std::size_t size) {
  if (lost_) return vanished("lost earlier");
  // full-write loop: a tty may take part of the bytes; wait for room with poll()
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    const int e = errno;
    if (n < 0 && e == EINTR) continue;
    if (n < 0 && (e == EAGAIN || e == EWOULDBLOCK)) {
      pollfd p{fd_, POLLOUT, 0};
      const int r = ::poll(&p, 1, 100);
      if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) return vanished("hang-up while writing");
      if (r == 0) return Error::io("serial port '" + device_ + "': write timed out (the line is not draining)");
      continue;
    }
    if (n < 0 && gone(e)) return vanished(std::strerror(e));
    return Error::io("serial port '" + device_ + "': write failed: " + (n < 0 ? std::strerror(e) : "no progress"));
  }
  return ok_status();
}

Result<std::size_t> SerialPort::read(std::uint8_t* data, std::size_t size, std::chrono::microseconds timeout) {
  if (lost_) return vanished("lost earlier");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const ssize_t n = ::read(fd_, data, size);
    if (n > 0) return static_cast<std::size_t>(n);
    const int e = errno;
    if (n < 0 && gone(e)) return vanished(std::strerror(e));
    if (n < 0 && e != EAGAIN && e != EWOULDBLOCK && e != EINTR)
      return Error::io("serial port '" + device_ + "': read failed: " + std::strerror(e));
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::size_t{0};
    pollfd p{fd_, POLLIN, 0};
    const int ms = static_cast<int>((left.count() + 999) / 1000);
    const int r = ::poll(&p, 1, ms);
    if (r < 0 && errno != EINTR) return Error::io("serial port '" + device_ + "': poll failed: " + std::strerror(errno));
    if (r > 0 && !(p.revents & POLLIN) && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) return vanished("hang-up");
    // readable, but read() gives 0 bytes: end of file, the other side closed
    if (r > 0 && (p.revents & POLLIN) && n == 0 && (p.revents & POLLHUP)) return vanished("end of file");
  }
}

void SerialPort::flush_input() {
  if (fd_ >= 0 && !lost_) tcflush(fd_, TCIFLUSH);
}

bool SerialPort::wait_alive(std::chrono::microseconds timeout) {
  if (lost_) return false;
  // POLLHUP / POLLERR are reported even when not asked for; ask for nothing so
  // pending input does not wake us
  pollfd p{fd_, 0, 0};
  const int r = ::poll(&p, 1, static_cast<int>((timeout.count() + 999) / 1000));
  if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) {
    lost_ = true;
    return false;
  }
  return true;
}

DryRunLine::DryRunLine() : start_(std::chrono::steady_clock::now()) {}

Status DryRunLine::write(const std::uint8_t* data, std::size_t size) {
  packets_.push_back({std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(),
                      std::vector<std::uint8_t>(data, data + size)});
  return ok_status();
}

bool DryRunLine::wait_alive(std::chrono::microseconds timeout) {
  std::this_thread::sleep_for(timeout);
  return true;
}

}  // namespace sinew
