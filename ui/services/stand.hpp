#pragma once
// The stand check of the design being edited (sim/stand_check.hpp), run off the UI thread:
// does it stand, what does it do if not, and which changes (tried) make it stand. The Body
// panel shows the report and applies the advice as one undo step.
#include <cstdint>
#include <optional>
#include <string>

#include "sim/stand_check.hpp"
#include "ui/background_task.hpp"
#include "ui/document.hpp"

namespace sinew::ui {

class Log;

struct StandCheck {
  BackgroundTask<StandReport> task;
  std::optional<StandReport> report;  // the last finished check
  std::uint64_t revision = 0;         // the document revision it checked
  std::string error;                  // why the last check could not run
  bool apply_requested = false;       // the panel asked for the advice to be applied (editor.cpp does it)
  bool fresh = false;                 // a check finished since the panel last drew (it scrolls to it)

  void start(const Document& doc);    // copies the design; a check already running is replaced
  void poll(const Document& doc, Log& log);
  // the advice made to the document, one undo step ("Stand check advice")
  void apply(Document& doc, Log& log);
  bool stale(const Document& doc) const { return report && revision != doc.revision(); }
};

}  // namespace sinew::ui
