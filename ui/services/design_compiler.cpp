// The design compiler service (ui/services/design_compiler.hpp): the design compiled off the UI thread.
#include "ui/services/design_compiler.hpp"

#include "model/compile.hpp"

namespace sinew::ui {

void DesignCompiler::poll(const Document& doc) {
  if (!doc.mesh()) {  // nothing to compile: nothing of an earlier design is shown
    model.reset();
    problem.clear();
  }
  if (auto r = task.poll()) {
    compiled_revision = compiling_revision;
    if (*r) {
      model = **r;
      problem.clear();
    } else {
      model.reset();
      problem = r->error().message;
    }
  }
  // recompile the design (off the UI thread) a moment after it stops changing
  if (doc.mesh() && compiled_revision != doc.revision() && compiling_revision != doc.revision() && !task.busy()) {
    compiling_revision = doc.revision();
    RobotSpec spec = doc.spec();
    auto mesh = doc.mesh();
    task.start("compiling the design", [spec, mesh](const std::atomic<bool>&) -> Result<std::shared_ptr<const Model>> {
      return compile_model(spec, mesh->tets);
    });
  }
}

void DesignCompiler::reset() {
  task.cancel();
  (void)task.poll();
  model.reset();
  problem.clear();
  compiled_revision = compiling_revision = 0;
}

}  // namespace sinew::ui
