#pragma once
// The design compiler service: the design compiled off the UI thread, for checks and motor nodes.
#include <cstdint>
#include <memory>
#include <string>

#include "model/model.hpp"
#include "ui/background_task.hpp"
#include "ui/document.hpp"

namespace sinew::ui {

// the design compiled (off the UI thread, once it stops changing): for checks and motor nodes
struct DesignCompiler {
  BackgroundTask<std::shared_ptr<const Model>> task;
  std::uint64_t compiled_revision = 0, compiling_revision = 0;
  std::shared_ptr<const Model> model;  // the current design compiled, if it compiles
  std::string problem;                 // why it does not compile, "" if it does
  // picks up a finished compile and starts the next one when the design changed
  void poll(const Document& doc);
  bool up_to_date(const Document& doc) const { return compiled_revision == doc.revision(); }
  // a new or opened design: nothing compiled yet (a compile of the previous one is dropped)
  void reset();
};

}  // namespace sinew::ui
