#pragma once
// The optimization service: the optimization job and the motion it shows (a run's, an
// opened result's, or the stand check's settling until a run's motion replaces it).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "job/optimization_job.hpp"
#include "ui/document.hpp"
#include "ui/services/log.hpp"

namespace sinew::ui {

// what a finished run did, in words for the Optimize panel and the log
struct RunVerdict {
  bool walks = false;         // along the target at a quarter of its speed or more
  bool evaluated = false;     // controls evaluated as given (a result opened), not optimized
  std::string headline;       // "walks at 4.1 mm/s (82% of the target's 5.0 mm/s), 1.9 body lengths/min"
  std::string heading;        // "heading: turned 2 deg (the target 0 deg)"
  std::string tried;          // "tried: 30 iterations (converged); gait discovery: 40 candidates, best 'sine'"
  std::string verdict;        // the result's verdict sentence (result_io.hpp: walks, turns, or no gait found)
};
RunVerdict run_verdict(const ResultRecord& result);

// the optimization job and the motion it shows
struct Optimization {
  OptimizationJob job;
  std::shared_ptr<const OptimizationSnapshot> snapshot = job.snapshot();  // latest from job
  bool shown_is_loaded = false;  // the motion is a result opened from a file (simulated by job)
  std::shared_ptr<const ResultRecord> loaded;  // that result as its file has it (its verdict, its iterations)
  std::string loaded_path;
  bool optimize_cables = false;          // "Optimize the cables too": co-design (job/codesign_task.hpp)
  std::uint64_t decided_sequence = 0;    // the last co-design snapshot accepted or discarded
  // an accepted co-design: the run's snapshot, now naming the design revision the acceptance made
  std::shared_ptr<const OptimizationSnapshot> adopted;
  std::uint64_t forgotten_sequence = 0;  // snapshots up to this one belong to a design no longer open
  std::uint64_t logged_sequence = 0;     // the last snapshot whose failure was logged
  std::uint64_t verdict_sequence = 0;    // the last snapshot whose verdict was logged
  // the stand check's settling (ui/services/stand.hpp), shown until a run publishes a motion
  std::shared_ptr<const OptimizationSnapshot> settling;
  std::uint64_t settling_since = 0;      // the job's sequence when the settling came

  // picks up the latest snapshot; a failure goes to the log in full, once; a finished
  // run's verdict too, once
  void poll(Log& log);
  // a new or opened design: stops the run and shows nothing of it any more
  void forget();
  bool busy() const { return job.busy(); }
  // the motion the playback panel shows, if any: the settling while it is newer than the
  // run's motion, else the run's (or the opened result's)
  const OptimizationSnapshot* shown() const {
    const OptimizationSnapshot* run = shown_run();
    if (settling && (!run || snapshot->sequence <= settling_since)) return settling.get();
    return run;
  }
  // the motion of a run or an opened result, never the settling (what motors and calibration play)
  const OptimizationSnapshot* shown_run() const {
    return snapshot && snapshot->best && snapshot->model ? snapshot.get() : nullptr;
  }
  bool shows_settling() const { return settling && shown() == settling.get(); }
  void show_settling(std::shared_ptr<const OptimizationSnapshot> motion);
  // the result computed for the design as it is now (to save with it), or null: an opened
  // result as its file has it, else the run's
  const ResultRecord* result_for(const Document& doc) const;
  // the verdict of the result shown in the Optimize panel (the opened file's own), if any
  const ResultRecord* verdict_result() const;
  // a co-design run has finished (or was cancelled) for the design as it is now and found cables
  // not accepted or discarded yet
  bool design_pending(const Document& doc) const;
  // the cables the co-design run shown has reached (while it runs, and until accepted or
  // discarded), point by point at rest [m]; null when there are none to show for this design
  const std::vector<std::vector<Eigen::Vector3d>>* candidate_cables(const Document& doc) const;
  // the found cable points (and the motor ranges refitted to them) replace the design's, as one
  // undo step; the run's motion then belongs to the new design. False (and why, in the log) if
  // nothing is pending or the found design does not fit this one
  bool accept_design(Document& doc, Log& log);
  // the found cables are dropped, and the run's motion with them (it was for those cables)
  void discard_design(const Document& doc, Log& log);
  // starts optimizing `gait` of the design (with optimize_cables: the cable points too) (from the shown result with warm_start); false if not started
  bool start(const Document& doc, const GaitSettings& gait, bool warm_start, Log& log);
  // simulates a result file's controls on the design; false if not started
  bool open_result(const std::string& path, const Document& doc, Log& log);
  // the same for a result already read (`path` names it in the log)
  bool open_record(std::shared_ptr<const ResultRecord> record, const std::string& path, const Document& doc, Log& log);
};

}  // namespace sinew::ui
