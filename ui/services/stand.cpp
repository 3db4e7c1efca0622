#include "ui/services/stand.hpp"

#include "ui/services/log.hpp"

namespace sinew::ui {

void StandCheck::start(const Document& doc) {
  if (!doc.mesh()) return;
  RobotSpec spec = doc.spec();
  TetMesh mesh = doc.mesh()->tets;
  revision = doc.revision();
  error.clear();
  task.start("checking whether it stands", [spec = std::move(spec), mesh = std::move(mesh)](const std::atomic<bool>& cancel) {
    StandCheckOptions o;
    o.cancel = &cancel;
    return check_stand(spec, mesh, o);
  });
}

void StandCheck::poll(const Document&, Log& log) {
  if (auto r = task.poll()) {
    if (!*r) {
      error = r->error().message;
      report.reset();
      log.add("stand check: " + error, true);
      return;
    }
    report = std::move(**r);
    fresh = true;
    log.add("stand check: the robot " + report->description, report->verdict != Stance::kStands);
  }
}

void StandCheck::apply(Document& doc, Log& log) {
  apply_requested = false;
  if (!report || report->advice.empty()) return;
  auto fixed = apply_stand_advice(doc.spec(), report->advice);
  if (!fixed) {
    log.add("stand check: the advice could not be applied: " + fixed.error().message, true);
    return;
  }
  doc.edit("Stand check advice", [&](RobotSpec& s) { s = *fixed; }, 0);
  log.add("stand check: applied " + std::to_string(report->advice.size()) + " change(s); Ctrl+Z undoes them");
  start(doc);  // and checks again, so the panel shows what it does now
}

}  // namespace sinew::ui
