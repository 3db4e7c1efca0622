#include "ui/services/stand.hpp"

#include "model/compile.hpp"
#include "ui/services/log.hpp"

namespace sinew::ui {

std::shared_ptr<const OptimizationSnapshot> settling_motion(const StandReport& report, std::shared_ptr<const Model> model,
                                                            std::uint64_t revision) {
  if (!model || report.frames.empty()) return nullptr;
  auto tr = std::make_shared<Trajectory>();
  tr->states = report.frames;
  tr->controls = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(report.frames.size()) - 1, model->num_motors());
  auto s = std::make_shared<OptimizationSnapshot>();
  s->state = JobState::kFinished;
  s->message = "settling (Check stand, motors off): the robot " + std::string(stance_word(report.verdict));
  s->design_revision = revision;
  s->controls = tr->controls;
  s->best = std::move(tr);
  s->model = std::move(model);
  return s;
}

void StandCheck::start(const Document& doc) {
  if (!doc.mesh()) return;
  RobotSpec spec = doc.spec();
  TetMesh mesh = doc.mesh()->tets;
  revision = doc.revision();
  error.clear();
  task.start("checking whether it stands",
             [spec = std::move(spec), mesh = std::move(mesh)](const std::atomic<bool>& cancel) -> Result<StandOutcome> {
               StandCheckOptions o;
               o.cancel = &cancel;
               o.keep_frames = true;  // the editor plays the settling
               auto r = check_stand(spec, mesh, o);
               if (!r) return r.error();
               StandOutcome out{std::move(*r), nullptr};
               if (auto m = compile_model(spec, mesh)) out.model = *m;  // it compiled for the check
               return out;
             });
}

bool StandCheck::poll(const Document&, Log& log) {
  auto r = task.poll();
  if (!r) return false;
  if (!*r) {
    error = r->error().message;
    report.reset();
    log.add("stand check: " + error, true);
    return false;
  }
  StandOutcome& out = **r;
  settling = settling_motion(out.report, out.model, revision);
  out.report.frames.clear();  // kept once, in the motion
  out.report.frames.shrink_to_fit();
  report = std::move(out.report);
  fresh = true;
  log.add("stand check: the robot " + report->description, report->verdict != Stance::kStands);
  return settling != nullptr;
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
