// The child-process guard: fork, run the body in the child, read its framed reply in
// the parent with a time cap and a cancellation flag, and turn every way the child can
// end into a value.
#include "mesh/isolate.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

namespace sinew {
namespace {

constexpr char kMagic[4] = {'S', 'N', 'W', 'R'};
constexpr size_t kHeaderBytes = 4 + 8;         // magic, payload length
constexpr size_t kTrailerBytes = 8;            // checksum
constexpr uint64_t kMaxPayload = 1ull << 32;   // 4 GiB: far above any mesh we accept

// FNV-1a over the payload: catches a torn or garbled reply, not an adversary
uint64_t checksum(std::string_view bytes) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void put_u64(char* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
uint64_t get_u64(const char* in) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(in[i])) << (8 * i);
  return v;
}

bool write_all(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", s);
  return buf;
}

// checks the frame and returns its payload
Result<std::string> unframe(const std::string& frame, const std::string& what, ErrorCode code) {
  const std::string bad = what + " sent a malformed reply (";
  if (frame.size() < kHeaderBytes + kTrailerBytes)
    return Error{code, bad + std::to_string(frame.size()) + " bytes, shorter than a header)"};
  if (std::memcmp(frame.data(), kMagic, 4) != 0) return Error{code, bad + "wrong header)"};
  const uint64_t length = get_u64(frame.data() + 4);
  if (length > kMaxPayload || frame.size() != kHeaderBytes + length + kTrailerBytes) {
    return Error{code, bad + "header announces " + std::to_string(length) + " bytes, " +
                                           std::to_string(frame.size() - std::min(frame.size(), kHeaderBytes +
                                                                                                    kTrailerBytes)) +
                                           " arrived)"};
  }
  std::string payload = frame.substr(kHeaderBytes, length);
  if (checksum(payload) != get_u64(frame.data() + kHeaderBytes + length))
    return Error{code, bad + "checksum mismatch)"};
  return payload;
}

}  // namespace

bool write_reply(int fd, std::string_view payload) {
  char header[kHeaderBytes];
  std::memcpy(header, kMagic, 4);
  put_u64(header + 4, payload.size());
  char trailer[kTrailerBytes];
  put_u64(trailer, checksum(payload));
  return write_all(fd, header, sizeof header) && write_all(fd, payload.data(), payload.size()) &&
         write_all(fd, trailer, sizeof trailer);
}

Result<std::string> run_isolated(const ChildBody& body, const IsolateOptions& options) {
  const std::string& what = options.what;
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    return Error{ErrorCode::kInternal, "cannot start " + what + ": pipe failed: " + std::strerror(errno) +
                                           " (too many open files? close some projects and retry)"};
  }
  const pid_t pid = fork();
  if (pid < 0) {
    const std::string reason = std::strerror(errno);
    close(fds[0]);
    close(fds[1]);
    return Error{ErrorCode::kInternal,
                 "cannot start " + what + ": fork failed: " + reason + " (out of memory or process limit?)"};
  }
  if (pid == 0) {
    // the child: only this thread exists here; run the body, reply, and leave without
    // running atexit handlers or flushing the parent's stdio buffers
    close(fds[0]);
    // drop every other descriptor: pipes of sibling children forked by other threads would
    // otherwise stay open here and delay their parents' end-of-reply
    const unsigned reply = static_cast<unsigned>(fds[1]);
    if (reply > 3) close_range(3, reply - 1, 0);
    close_range(reply + 1, ~0U, 0);
    const int devnull = open("/dev/null", O_WRONLY);
    if (devnull >= 0) dup2(devnull, STDOUT_FILENO);  // TetGen and assimp may print
    signal(SIGPIPE, SIG_DFL);
    try {
      body(fds[1]);
    } catch (...) {
      _exit(125);
    }
    _exit(0);
  }

  // the parent: collect the reply until the child closes its end
  close(fds[1]);
  const int fd = fds[0];
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const bool capped = options.time_limit_s > 0.0;
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(capped ? options.time_limit_s : 0.0));
  auto kill_and_reap = [&] {
    kill(pid, SIGKILL);
    int st = 0;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
    }
    close(fd);
  };
  auto stop_reason = [&]() -> const char* {
    if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) return "cancelled";
    if (capped && Clock::now() >= deadline) return "timeout";
    return nullptr;
  };
  auto stopped = [&](const char* reason) -> Error {
    kill_and_reap();
    if (std::strcmp(reason, "cancelled") == 0) return Error{ErrorCode::kCancelled, what + " was cancelled"};
    return Error{options.failure_code, what + " did not finish within the time limit of " + seconds_text(options.time_limit_s) +
                          " s and was stopped; simplify the input (fewer faces, a coarser size bound) or raise "
                          "the time limit"};
  };

  std::string frame;
  char buf[1 << 16];
  for (;;) {
    if (const char* r = stop_reason()) return stopped(r);
    pollfd p{fd, POLLIN, 0};
    const int n = poll(&p, 1, 20);  // 20 ms: the latency of cancel and timeout
    if (n < 0) {
      if (errno == EINTR) continue;
      kill_and_reap();
      return Error{ErrorCode::kInternal, what + ": poll failed: " + std::strerror(errno)};
    }
    if (n == 0) continue;
    const ssize_t got = read(fd, buf, sizeof buf);
    if (got < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      kill_and_reap();
      return Error{ErrorCode::kInternal, what + ": reading its reply failed: " + std::strerror(errno)};
    }
    if (got == 0) break;  // the child closed the pipe: it ended or is ending
    if (frame.size() + static_cast<size_t>(got) > kHeaderBytes + kMaxPayload + kTrailerBytes) {
      kill_and_reap();
      return Error{ErrorCode::kInternal, what + " sent an oversized reply and was stopped"};
    }
    frame.append(buf, static_cast<size_t>(got));
  }
  close(fd);

  // reap it, still under the time cap (it may hang after closing the pipe)
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      status = -1;  // SIGCHLD ignored by the application: judge by the reply alone
      break;
    }
    if (const char* r = stop_reason()) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (std::strcmp(r, "cancelled") == 0) return Error{ErrorCode::kCancelled, what + " was cancelled"};
      return Error{options.failure_code, what + " did not exit within the time limit of " + seconds_text(options.time_limit_s) +
                            " s and was stopped"};
    }
    usleep(2000);
  }

  if (status != -1 && WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = strsignal(sig);
    return Error{options.failure_code, what + " crashed (signal " + std::to_string(sig) + ", " + (name ? name : "unknown") +
                          "); the input probably triggers a bug in it: repair or simplify the input and retry"};
  }
  if (status != -1 && WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    return Error{options.failure_code, what + " exited with status " + std::to_string(WEXITSTATUS(status)) +
                          " without finishing; repair or simplify the input and retry"};
  }
  if (frame.empty()) return Error{options.failure_code, what + " ended without sending a reply"};
  return unframe(frame, what, options.failure_code);
}

void ReplyWriter::i64(int64_t v) {
  char b[8];
  put_u64(b, static_cast<uint64_t>(v));
  bytes_.append(b, 8);
}
void ReplyWriter::f64(double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  i64(static_cast<int64_t>(bits));
}
void ReplyWriter::str(std::string_view s) {
  i64(static_cast<int64_t>(s.size()));
  bytes_.append(s.data(), s.size());
}
void ReplyWriter::raw(const void* data, size_t size) { bytes_.append(static_cast<const char*>(data), size); }

bool ReplyReader::raw(void* data, size_t size) {
  if (size > remaining()) {
    pos_ = bytes_.size();
    return false;
  }
  if (size > 0) std::memcpy(data, bytes_.data() + pos_, size);
  pos_ += size;
  return true;
}
bool ReplyReader::u8(uint8_t& v) { return raw(&v, 1); }
bool ReplyReader::i64(int64_t& v) {
  char b[8];
  if (!raw(b, 8)) return false;
  v = static_cast<int64_t>(get_u64(b));
  return true;
}
bool ReplyReader::f64(double& v) {
  int64_t bits;
  if (!i64(bits)) return false;
  std::memcpy(&v, &bits, 8);
  return true;
}
bool ReplyReader::str(std::string& s, size_t max_size) {
  int64_t n;
  if (!i64(n) || n < 0 || static_cast<uint64_t>(n) > max_size || static_cast<size_t>(n) > remaining()) return false;
  s.assign(bytes_.data() + pos_, static_cast<size_t>(n));
  pos_ += static_cast<size_t>(n);
  return true;
}

}  // namespace sinew
