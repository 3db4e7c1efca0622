// The background calibration (job/calibration_job.hpp).
#include "job/calibration_job.hpp"

#include <cstdio>
#include <exception>
#include <utility>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace sinew {

CalibrationJob::CalibrationJob() : snapshot_(std::make_shared<CalibrationSnapshot>()) {}

CalibrationJob::~CalibrationJob() { cancel_and_wait(); }

Status CalibrationJob::start(CalibrationRequest request) {
  if (busy_.load()) return Error::invalid("a calibration is already running: cancel it first");
  if (!request.mesh) return Error::invalid("calibrate: the design has no body mesh");
  if (!request.tracking) return Error::invalid("calibrate: open a tracking file first (File > Open tracking...)");
  if (request.options.fit.empty()) return Error::invalid("calibrate: choose at least one parameter to fit");
  if (worker_.joinable()) worker_.join();
  cancel_.store(false);
  busy_.store(true);
  auto s = std::make_shared<CalibrationSnapshot>();
  s->state = JobState::kPreparing;
  s->message = "settling the robot and simulating the played controls";
  s->design_revision = request.design_revision;
  s->fit = request.options.fit;
  for (ModelParameter p : s->fit) s->names.push_back(parameter_name(p));
  publish(s);
  worker_ = std::thread([this, r = std::move(request)]() mutable { run(std::move(r)); });
  return Ok{};
}

void CalibrationJob::cancel() { cancel_.store(true); }

void CalibrationJob::cancel_and_wait() {
  cancel_.store(true);
  if (worker_.joinable()) worker_.join();
}

bool CalibrationJob::busy() const { return busy_.load(); }

std::shared_ptr<const CalibrationSnapshot> CalibrationJob::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return snapshot_;
}

void CalibrationJob::publish(std::shared_ptr<CalibrationSnapshot> s) {
  std::lock_guard<std::mutex> lock(mutex_);
  s->sequence = ++sequence_;
  snapshot_ = std::move(s);
}

void CalibrationJob::run(CalibrationRequest request) {
#ifdef __linux__
  // nice is per thread on Linux, and the sensitivity workers started from here inherit it
  if (request.nice_increment > 0) {
    const auto tid = static_cast<id_t>(syscall(SYS_gettid));
    (void)setpriority(PRIO_PROCESS, tid, getpriority(PRIO_PROCESS, tid) + request.nice_increment);
  }
#endif
  CalibrationSnapshot work = *snapshot();
  auto publish_copy = [&](JobState state, std::string message) {
    work.state = state;
    work.message = std::move(message);
    publish(std::make_shared<CalibrationSnapshot>(work));
  };
  // nothing thrown below may end the process: the run fails with the reason, the design is untouched
  try {
    CalibrationOptions options = request.options;
    options.cancel = &cancel_;
    const auto on_iteration = [&](const CalibrationIteration& it) {
      work.iterations.push_back(it);
      char msg[160];
      std::snprintf(msg, sizeof msg, "iteration %d: marker error %.2f mm RMS", it.iteration, it.rms_error_m * 1e3);
      publish_copy(JobState::kRunning, msg);
    };
    Result<CalibrationReport> r =
        calibrate(request.spec, *request.mesh, request.controls, *request.tracking, options, on_iteration);
    if (!r) {
      publish_copy(r.error().code == ErrorCode::kCancelled ? JobState::kCancelled : JobState::kFailed, r.error().message);
    } else {
      work.iterations = r->iterations;
      work.report = std::make_shared<const CalibrationReport>(std::move(*r));
      char msg[200];
      std::snprintf(msg, sizeof msg, "%s: marker error %.2f mm RMS before, %.2f mm after (%s)",
                    work.report->cancelled ? "cancelled" : "done", work.report->rms_error_before_m * 1e3,
                    work.report->rms_error_after_m * 1e3, work.report->stop_reason.c_str());
      publish_copy(work.report->cancelled ? JobState::kCancelled : JobState::kFinished, msg);
    }
  } catch (const std::exception& e) {
    publish_copy(JobState::kFailed, std::string("failed: ") + e.what() + "; the design is unchanged");
  }
  busy_.store(false);
}

}  // namespace sinew
