#include "job/job_worker.hpp"

namespace sinew {

const char* to_string(JobState state) {
  switch (state) {
    case JobState::kIdle: return "idle";
    case JobState::kPreparing: return "preparing";
    case JobState::kRunning: return "running";
    case JobState::kFinished: return "finished";
    case JobState::kFailed: return "failed";
    case JobState::kCancelled: return "cancelled";
  }
  return "unknown";
}

}  // namespace sinew
