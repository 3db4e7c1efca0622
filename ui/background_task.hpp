#pragma once
// One piece of slow work (importing or meshing a surface, compiling a design)
// run off the UI thread: start it with a function, poll for its result each
// frame. The function gets a cancel flag it should check; a cancelled or
// superseded task's result is dropped. Nothing is shared with the UI thread but
// the finished value, handed over under a mutex.
#include <atomic>
#include <exception>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "common/result.hpp"

namespace sinew::ui {

template <class T>
class BackgroundTask {
 public:
  BackgroundTask() = default;
  ~BackgroundTask() { cancel_and_join(); }
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;

  // starts `work` (cancelling and joining any previous run); `what` says what it does
  void start(std::string what, std::function<Result<T>(const std::atomic<bool>& cancel)> work) {
    cancel_and_join();
    cancel_ = std::make_shared<std::atomic<bool>>(false);
    what_ = std::move(what);
    busy_ = true;
    started_ = std::chrono::steady_clock::now();
    auto cancel = cancel_;
    thread_ = std::thread([this, cancel, work = std::move(work)] {
      // as the engine's jobs (job/job_worker.hpp): what the work throws fails it, never the editor
      Result<T> r = Error{ErrorCode::kInternal, ""};
      try {
        r = work(*cancel);
      } catch (const std::exception& e) {
        r = Error{ErrorCode::kInternal, what_ + " failed: " + e.what() + "; the design is unchanged"};
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (!cancel->load()) done_.emplace(std::move(r));
      finished_ = true;
    });
  }
  void cancel() {
    if (cancel_) cancel_->store(true);
  }
  bool busy() const { return busy_; }
  const std::string& what() const { return what_; }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count(); }
  // the result once the work finished (and was not cancelled); once
  std::optional<Result<T>> poll() {
    std::optional<Result<T>> out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!finished_) return out;
      out.swap(done_);
      finished_ = false;
    }
    if (thread_.joinable()) thread_.join();
    busy_ = false;
    return out;
  }

 private:
  void cancel_and_join() {
    cancel();
    if (thread_.joinable()) thread_.join();
    std::lock_guard<std::mutex> lock(mutex_);
    done_.reset();
    finished_ = false;
    busy_ = false;
  }
  std::shared_ptr<std::atomic<bool>> cancel_;
  std::thread thread_;
  std::mutex mutex_;
  std::optional<Result<T>> done_;
  bool finished_ = false;
  bool busy_ = false;  // UI thread only
  std::string what_;
  std::chrono::steady_clock::time_point started_{};
};

}  // namespace sinew::ui
