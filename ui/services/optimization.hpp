#pragma once
// The optimization service: the optimization job and the motion it shows.
#include <cstdint>
#include <memory>
#include <string>

#include "job/optimization_job.hpp"
#include "ui/document.hpp"
#include "ui/services/log.hpp"

namespace sinew::ui {

// the optimization job and the motion it shows
struct Optimization {
  OptimizationJob job;
  std::shared_ptr<const OptimizationSnapshot> snapshot = job.snapshot();  // latest from job
  bool shown_is_loaded = false;  // the motion is a result opened from a file (simulated by job)
  std::uint64_t forgotten_sequence = 0;  // snapshots up to this one belong to a design no longer open
  std::uint64_t logged_sequence = 0;     // the last snapshot whose failure was logged

  // picks up the latest snapshot; a failure goes to the log in full, once
  void poll(Log& log);
  // a new or opened design: stops the run and shows nothing of it any more
  void forget();
  bool busy() const { return job.busy(); }
  // the motion the playback panel shows, if any
  const OptimizationSnapshot* shown() const {
    return snapshot && snapshot->best && snapshot->model ? snapshot.get() : nullptr;
  }
  // starts optimizing `gait` of the design (from the shown result with warm_start); false if not started
  bool start(const Document& doc, const GaitSettings& gait, bool warm_start, Log& log);
  // simulates a result file's controls on the design; false if not started
  bool open_result(const std::string& path, const Document& doc, Log& log);
};

}  // namespace sinew::ui
