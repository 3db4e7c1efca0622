#pragma once
// The calibration service: the calibration job, the Calibrate panel's settings, applying a fit.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "calib/calibrate.hpp"
#include "job/calibration_job.hpp"
#include "job/optimization_job.hpp"
#include "ui/document.hpp"
#include "ui/services/log.hpp"
#include "ui/services/tracking.hpp"

namespace sinew::ui {

// what the Calibrate panel asks for
struct CalibrationSettings {
  std::vector<ModelParameter> fit = {ModelParameter::kYoungsModulus, ModelParameter::kFriction};
  bool controls_from_file = false;  // else the shown motion's controls (the current result)
  std::string controls_path;        // a result file (its zero-slack u_post, as `play` sends) or a controls file
  bool align_rigid = false;
  double time_offset = 0;           // [s]
  int max_iterations = 10;
};

// the calibration job and what it shows; the design changes only on apply
struct Calibration {
  CalibrationJob job;
  std::shared_ptr<const CalibrationSnapshot> snapshot = job.snapshot();
  CalibrationSettings settings;
  std::uint64_t forgotten_sequence = 0;  // snapshots up to this one belong to a design no longer open
  std::uint64_t logged_sequence = 0;     // the last snapshot whose failure was logged
  std::uint64_t applied_sequence = 0;    // the snapshot whose fit was applied to the design
  std::uint64_t applied_revision = 0;    // the design's revision right after applying it

  void poll(Log& log);
  void forget();
  bool busy() const { return job.busy(); }
  // the controls to fit against: the shown motion's, or the settings' file; an error in words
  Result<Eigen::MatrixXd> played_controls(const Document& doc, const OptimizationSnapshot* shown) const;
  // starts fitting; false (and logged) if it cannot start
  bool start(const Document& doc, const OptimizationSnapshot* shown, const Tracking& tracking, Log& log);
  // a finished fit for this very design (the revision it started from), not applied yet
  bool can_apply(const Document& doc) const;
  // writes the fitted values into the design as one undo step; earlier results become stale
  // (they were computed for the design before); false (and logged) if it cannot
  bool apply(Document& doc, Log& log);
};

}  // namespace sinew::ui
