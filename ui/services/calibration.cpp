// The calibration service (ui/services/calibration.hpp): the calibration job and applying its fit.
#include "ui/services/calibration.hpp"

#include <algorithm>
#include <cstdio>

#include "io/controls_io.hpp"

namespace sinew::ui {

void Calibration::poll(Log& log) {
  auto s = job.snapshot();
  if (s->sequence <= forgotten_sequence) {
    if (!snapshot || snapshot->state != JobState::kIdle) snapshot = std::make_shared<CalibrationSnapshot>();
    return;
  }
  snapshot = s;
  if (s->state == JobState::kFailed && s->sequence > logged_sequence) {
    log.add("calibration failed: " + s->message, true);
    logged_sequence = s->sequence;
  }
}

void Calibration::forget() {
  job.cancel_and_wait();
  forgotten_sequence = job.snapshot()->sequence;
  snapshot = std::make_shared<CalibrationSnapshot>();
  applied_sequence = applied_revision = 0;
}

Result<Eigen::MatrixXd> Calibration::played_controls(const Document& doc, const OptimizationSnapshot* shown) const {
  if (!settings.controls_from_file) {
    if (!shown || shown->controls.rows() == 0)
      return Error::invalid("no motion to take the played controls from: optimize, open a result, or choose a controls file");
    if (shown->design_revision != doc.revision())
      return Error::invalid("the shown motion was computed for an earlier version of the design: its controls may not be "
                            "the ones played; optimize again or choose a controls file");
    return shown->controls;
  }
  if (settings.controls_path.empty()) return Error::invalid("choose the controls file that was played");
  auto seq = load_controls(settings.controls_path);
  if (!seq) return seq.error();
  // a result file's zero-slack controls are what `play` sends to the motors
  ControlSequence played = *seq;
  if (!seq->values_post.empty() && !seq->values_post.front().empty()) played.values = seq->values_post;
  std::vector<std::string> names;
  for (const auto& m : doc.spec().motors) names.push_back(m.name);
  return match_controls(played, names, doc.spec().simulation.time_step, played.length(), settings.controls_path);
}

bool Calibration::start(const Document& doc, const OptimizationSnapshot* shown, const Tracking& tracking, Log& log) {
  if (job.busy()) {
    log.add("a calibration is already running: cancel it first", true);
    return false;
  }
  if (!doc.mesh()) {
    log.add("the design has no body yet: import and tetrahedralize a mesh first", true);
    return false;
  }
  if (!tracking.data) {
    log.add("open the tracking file first (File > Open tracking...)", true);
    return false;
  }
  auto u = played_controls(doc, shown);
  if (!u) {
    log.add("calibration not started: " + u.error().message, true);
    return false;
  }
  CalibrationRequest req;
  req.spec = doc.spec();
  req.mesh = std::shared_ptr<const TetMesh>(doc.mesh(), &doc.mesh()->tets);
  req.controls = std::move(*u);
  req.controls_source = settings.controls_from_file ? settings.controls_path : std::string("the shown motion");
  req.tracking = tracking.data;
  req.options.fit = settings.fit;
  req.options.align_rigid = settings.align_rigid;
  req.options.time_offset = settings.time_offset;
  req.options.max_iterations = settings.max_iterations;
  req.design_revision = doc.revision();
  req.nice_increment = 10;  // the editor's frames come first, as for the optimization
  if (auto st = job.start(std::move(req)); !st) {
    log.add(st.error().message, true);
    return false;
  }
  applied_sequence = 0;
  log.add("started calibrating against " + tracking.path);
  return true;
}

bool Calibration::can_apply(const Document& doc) const {
  return snapshot && snapshot->report && !job.busy() && snapshot->design_revision == doc.revision() &&
         applied_sequence != snapshot->sequence &&
         std::any_of(snapshot->report->parameters.begin(), snapshot->report->parameters.end(),
                     [](const ParameterFit& p) { return p.identifiable; });
}

bool Calibration::apply(Document& doc, Log& log) {
  if (!snapshot || !snapshot->report) {
    log.add("no calibration to apply: run one first", true);
    return false;
  }
  if (applied_sequence == snapshot->sequence) {
    log.add("this calibration is already applied (Ctrl+Z undoes it)", true);
    return false;
  }
  if (snapshot->design_revision != doc.revision()) {
    log.add("the design changed since this calibration started: calibrate again to apply a fit to it", true);
    return false;
  }
  const CalibrationReport& rep = *snapshot->report;
  std::string what;
  for (const ParameterFit& p : rep.parameters) {
    char b[160];
    if (p.identifiable) std::snprintf(b, sizeof b, "%s %.4g -> %.4g %s", p.field.c_str(), p.initial, p.value, p.unit.c_str());
    else std::snprintf(b, sizeof b, "%s kept (%s)", p.field.c_str(), p.note.empty() ? "not identifiable" : p.note.c_str());
    what += (what.empty() ? "" : "; ") + std::string(b);
  }
  doc.edit("Apply calibration", [&](RobotSpec& s) { s = apply_calibration(s, rep); }, 0);
  applied_sequence = snapshot->sequence;
  applied_revision = doc.revision();
  log.add("applied the calibration: " + what + " (earlier results are stale; Ctrl+Z undoes it)");
  return true;
}

}  // namespace sinew::ui
