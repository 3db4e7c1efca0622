// The background calibration (job/calibration_job.hpp).
#include "job/calibration_job.hpp"

#include "job/calibrate_task.hpp"

#include <cstdio>
#include <utility>

namespace sinew {

CalibrationJob::CalibrationJob() = default;

CalibrationJob::~CalibrationJob() { cancel_and_wait(); }

Status CalibrationJob::start(CalibrationRequest request) {
  if (busy()) return Error::invalid("a calibration is already running: cancel it first");
  if (!request.mesh) return Error::invalid("calibrate: the design has no body mesh");
  if (!request.tracking) return Error::invalid("calibrate: open a tracking file first (File > Open tracking...)");
  if (request.options.fit.empty()) return Error::invalid("calibrate: choose at least one parameter to fit");
  auto s = std::make_shared<CalibrationSnapshot>();
  s->state = JobState::kPreparing;
  s->message = "settling the robot and simulating the played controls";
  s->design_revision = request.design_revision;
  s->fit = request.options.fit;
  for (ModelParameter p : s->fit) s->names.push_back(parameter_name(p));
  const int nice = request.nice_increment;
  return worker_.start(s, nice, [this, r = std::move(request)] { run(r); }, "a calibration", "the design is unchanged");
}

void CalibrationJob::cancel() { worker_.cancel(); }
void CalibrationJob::cancel_and_wait() { worker_.cancel_and_wait(); }
bool CalibrationJob::busy() const { return worker_.busy(); }
std::shared_ptr<const CalibrationSnapshot> CalibrationJob::snapshot() const { return worker_.snapshot(); }

void CalibrationJob::run(const CalibrationRequest& request) {
  CalibrationSnapshot work = *snapshot();
  auto publish_copy = [&](JobState state, std::string message) {
    work.state = state;
    work.message = std::move(message);
    worker_.publish(std::make_shared<CalibrationSnapshot>(work));
  };
  CalibrationOptions options = request.options;
  options.cancel = &worker_.cancel_flag();
  const auto on_iteration = [&](const CalibrationIteration& it) {
    work.iterations.push_back(it);
    publish_copy(JobState::kRunning, calibration_progress_text(it, request.options.fit));
  };
  Result<CalibrationReport> r =
      calibrate(request.spec, *request.mesh, request.controls, *request.tracking, options, on_iteration);
  if (!r) {
    publish_copy(r.error().code == ErrorCode::kCancelled ? JobState::kCancelled : JobState::kFailed, r.error().message);
    return;
  }
  work.iterations = r->iterations;
  work.report = std::make_shared<const CalibrationReport>(std::move(*r));
  char msg[200];
  std::snprintf(msg, sizeof msg, "%s: marker error %.2f mm RMS before, %.2f mm after (%s)",
                work.report->cancelled ? "cancelled" : "done", work.report->rms_error_before_m * 1e3,
                work.report->rms_error_after_m * 1e3, work.report->stop_reason.c_str());
  publish_copy(work.report->cancelled ? JobState::kCancelled : JobState::kFinished, msg);
}

}  // namespace sinew
