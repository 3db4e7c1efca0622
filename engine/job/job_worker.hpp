#pragma once
// The machinery every background job shares (MuJoCo simulate's pattern, STYLE.md 10): one
// worker thread at a lower CPU priority, a cancel flag, and immutable snapshots published
// under a mutex for the UI to read whenever it draws. What the job does is the body it is
// started with; anything the body throws ends the run as failed with the reason (a CHOLMOD
// allocation failure, std::bad_alloc), never the process. `Snapshot` has `state`
// (JobState), `message` and `sequence`.
#include <atomic>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "common/result.hpp"

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace sinew {

enum class JobState { kIdle, kPreparing, kRunning, kFinished, kFailed, kCancelled };
const char* to_string(JobState state);
inline bool is_final(JobState s) {
  return s == JobState::kFinished || s == JobState::kFailed || s == JobState::kCancelled;
}

// lowers the calling thread's CPU priority by `increment` (Linux nice is per thread, and the
// threads it starts inherit it); nothing elsewhere
inline void lower_thread_priority(int increment) {
#ifdef __linux__
  if (increment > 0) {
    const auto tid = static_cast<id_t>(syscall(SYS_gettid));
    (void)setpriority(PRIO_PROCESS, tid, getpriority(PRIO_PROCESS, tid) + increment);
  }
#else
  (void)increment;
#endif
}

template <class Snapshot>
class JobWorker {
 public:
  JobWorker() : snapshot_(std::make_shared<Snapshot>()) {}
  ~JobWorker() { cancel_and_wait(); }
  JobWorker(const JobWorker&) = delete;
  JobWorker& operator=(const JobWorker&) = delete;

  // publishes `first`, then runs `body` on the worker thread at `nice_increment` lower
  // priority; a failure says `what` is busy when one still runs. If the body throws, the
  // last snapshot is published again as failed, its message the reason and `on_throw`.
  // A run whose last snapshot is final (finished, failed, cancelled) is over for whoever reads
  // it, though its thread may still be freeing what it built: a start waits for that thread
  // instead of calling the run still busy (a caller that saw "finished" and starts again once
  // got "already running").
  Status start(std::shared_ptr<Snapshot> first, int nice_increment, std::function<void()> body, const std::string& what,
               std::string on_throw) {
    if (busy_.load() && !is_final(snapshot()->state))
      return Error::invalid(what + " is already running: cancel it first");
    if (worker_.joinable()) worker_.join();
    cancel_.store(false);
    busy_.store(true);
    publish(std::move(first));
    worker_ = std::thread([this, nice_increment, body = std::move(body), on_throw = std::move(on_throw)] {
      lower_thread_priority(nice_increment);
      try {
        body();
      } catch (const std::exception& e) {
        auto s = std::make_shared<Snapshot>(*snapshot());
        s->state = JobState::kFailed;
        s->message = std::string("failed: ") + e.what() + "; " + on_throw;
        publish(std::move(s));
      }
      busy_.store(false);
    });
    return Ok{};
  }
  void cancel() { cancel_.store(true); }  // returns at once
  void cancel_and_wait() {
    cancel_.store(true);
    if (worker_.joinable()) worker_.join();
  }
  bool busy() const { return busy_.load(); }
  const std::atomic<bool>& cancel_flag() const { return cancel_; }
  bool cancelled() const { return cancel_.load(); }

  std::shared_ptr<const Snapshot> snapshot() const {  // never null
    std::lock_guard<std::mutex> lock(mutex_);
    return snapshot_;
  }
  void publish(std::shared_ptr<Snapshot> s) {
    std::lock_guard<std::mutex> lock(mutex_);
    s->sequence = ++sequence_;
    snapshot_ = std::move(s);
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const Snapshot> snapshot_;
  std::atomic<bool> cancel_{false};
  std::atomic<bool> busy_{false};
  std::thread worker_;
  std::uint64_t sequence_ = 0;
};

}  // namespace sinew
