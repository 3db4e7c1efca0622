#pragma once
// One piece of slow work (importing or meshing a surface, compiling a design) run off the
// UI thread on the engine's job machinery (job/job_worker.hpp: the thread, the cancel flag,
// the catch): start it with a function, poll for its result each frame. The function gets
// the cancel flag it should check; a cancelled or superseded task's result is dropped.
// Nothing is shared with the UI thread but the finished value, in the worker's last
// snapshot.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "common/result.hpp"
#include "job/job_worker.hpp"

namespace sinew::ui {

template <class T>
class BackgroundTask {
 public:
  BackgroundTask() = default;
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;

  // starts `work` (cancelling and joining any previous run); `what` says what it does
  void start(std::string what, std::function<Result<T>(const std::atomic<bool>& cancel)> work) {
    worker_.cancel_and_wait();
    what_ = std::move(what);
    busy_ = true;
    started_ = std::chrono::steady_clock::now();
    auto first = std::make_shared<Snapshot>();
    first->state = JobState::kRunning;
    const Status st = worker_.start(
        first, 0,
        [this, work = std::move(work)] {
          auto done = std::make_shared<Snapshot>();
          done->result = std::make_shared<Result<T>>(work(worker_.cancel_flag()));
          done->state = worker_.cancelled() ? JobState::kCancelled : JobState::kFinished;
          worker_.publish(std::move(done));
        },
        what_, "the design is unchanged");
    if (!st) {  // cannot happen after cancel_and_wait; said rather than lost
      auto failed = std::make_shared<Snapshot>();
      failed->state = JobState::kFailed;
      failed->message = st.error().message;
      worker_.publish(std::move(failed));
    }
  }
  void cancel() { worker_.cancel(); }
  bool busy() const { return busy_; }
  const std::string& what() const { return what_; }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count(); }
  // the result once the work finished (and was not cancelled); once
  std::optional<Result<T>> poll() {
    if (!busy_) return std::nullopt;
    const std::shared_ptr<const Snapshot> s = worker_.snapshot();
    if (s->state == JobState::kRunning || worker_.busy()) return std::nullopt;
    busy_ = false;
    if (s->state == JobState::kCancelled) return std::nullopt;
    if (s->state == JobState::kFailed || !s->result)  // the work threw: the worker's message says what
      return Result<T>(Error{ErrorCode::kInternal, what_ + " " + s->message});
    return std::move(*s->result);
  }

 private:
  struct Snapshot {
    JobState state = JobState::kIdle;
    std::string message;
    std::uint64_t sequence = 0;
    std::shared_ptr<Result<T>> result;  // moved out by poll(), once
  };
  JobWorker<Snapshot> worker_;  // its destructor cancels and joins
  bool busy_ = false;           // UI thread only
  std::string what_;
  std::chrono::steady_clock::time_point started_{};
};

}  // namespace sinew::ui
