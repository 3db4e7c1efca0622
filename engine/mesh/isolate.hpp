#pragma once
// Running fragile third-party code (TetGen, assimp) in a child process, so that a
// segfault, abort, exit or endless loop inside it becomes an Error for the caller
// instead of a dead or frozen editor. The child writes one framed reply over a pipe;
// the parent polls it with a time cap and a cancellation flag, kills and reaps the
// child on timeout or cancel, and checks the reply's header, length and checksum.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "common/result.hpp"

namespace sinew {

struct IsolateOptions {
  double time_limit_s = 60.0;                  // wall-clock cap for the child [s]; <= 0 means no cap
  const std::atomic<bool>* cancel = nullptr;   // set to true (from any thread) to stop the child early
  std::string what = "the child process";      // names the work in messages ("TetGen", "assimp import")
  ErrorCode failure_code = ErrorCode::kMeshing;  // the code of a crash, exit, timeout or malformed reply
};

// the child's side: runs in the forked child with the pipe's write end; it must send its
// reply with write_reply() (or write raw bytes, in tests) and return; the guard then _exits
using ChildBody = std::function<void(int reply_fd)>;

// sends one framed reply (magic, length, payload, checksum); async-signal-safe apart from
// the payload the caller built before
bool write_reply(int fd, std::string_view payload);

// forks, runs body in the child and returns the child's reply payload, or an Error that says
// how the child ended: crashed with signal N, exited without a reply, timed out, cancelled
// (ErrorCode::kCancelled), or sent a malformed reply. The process that calls this survives
// whatever the body does. Call it from any thread: the child only runs the body and _exits
// (glibc keeps malloc usable after fork; the body must not take other locks).
Result<std::string> run_isolated(const ChildBody& body, const IsolateOptions& options = {});

// bounds-checked little-endian serialization for the replies
class ReplyWriter {
 public:
  void u8(uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void i64(int64_t v);
  void f64(double v);
  void str(std::string_view s);
  void raw(const void* data, size_t size);
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class ReplyReader {
 public:
  explicit ReplyReader(std::string_view bytes) : bytes_(bytes) {}
  // each returns false (and leaves the reader failed) when the bytes run out
  bool u8(uint8_t& v);
  bool i64(int64_t& v);
  bool f64(double& v);
  bool str(std::string& s, size_t max_size);
  bool raw(void* data, size_t size);
  bool at_end() const { return pos_ == bytes_.size(); }
  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  size_t pos_ = 0;
};

}  // namespace sinew
