#pragma once
// The stand check of the design being edited (sim/stand_check.hpp), run off the UI thread:
// does it stand, what does it do if not, and which changes (tried) make it stand. The Body
// panel shows the report and applies the advice as one undo step; the settling itself is
// kept as a motion the Playback panel plays (until an optimization's motion replaces it).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "job/optimization_job.hpp"
#include "sim/stand_check.hpp"
#include "ui/background_task.hpp"
#include "ui/document.hpp"

namespace sinew::ui {

class Log;

// a finished check: the report and the design compiled as it was settled
struct StandOutcome {
  StandReport report;
  std::shared_ptr<const Model> model;
};

// the settling as a motion to play: its frames with the motors off, for `revision`
// (null without frames)
std::shared_ptr<const OptimizationSnapshot> settling_motion(const StandReport& report, std::shared_ptr<const Model> model,
                                                            std::uint64_t revision);

struct StandCheck {
  BackgroundTask<StandOutcome> task;
  std::optional<StandReport> report;  // the last finished check (without its frames)
  std::uint64_t revision = 0;         // the document revision it checked
  std::string error;                  // why the last check could not run
  bool apply_requested = false;       // the panel asked for the advice to be applied (editor.cpp does it)
  bool fresh = false;                 // a check finished since the panel last drew (it scrolls to it)
  std::shared_ptr<const OptimizationSnapshot> settling;  // the last check's settling, as a motion

  void start(const Document& doc);    // copies the design; a check already running is replaced
  // true when a check finished with a settling to show (in `settling`)
  bool poll(const Document& doc, Log& log);
  // the advice made to the document, one undo step ("Stand check advice")
  void apply(Document& doc, Log& log);
  bool stale(const Document& doc) const { return report && revision != doc.revision(); }
};

}  // namespace sinew::ui
