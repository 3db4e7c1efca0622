// The optimization service (ui/services/optimization.hpp): the optimization job and the motion it shows.
#include "ui/services/optimization.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/result_io.hpp"

namespace sinew::ui {

RunVerdict run_verdict(const ResultRecord& r) {
  RunVerdict v;
  v.verdict = r.verdict;
  const double target = r.gait ? r.gait->target.speed : 0;           // [m/s]
  const double speed = r.speed_body_lengths_per_min * r.body_length / 60;  // [m/s] along the target
  const double ratio = target > 0 ? speed / target : 0;
  // the verdict's own threshold (opt/optimizer.cpp gait_verdict): a quarter of the target's speed
  v.walks = target > 0 ? ratio >= 0.25 : speed > 0;
  v.evaluated = r.gait && r.gait->iterations == 0 && r.discovery_evaluations == 0;
  char b[320];
  if (v.walks)
    std::snprintf(b, sizeof b, "walks at %.1f mm/s, %.0f%% of the target's %.1f mm/s (%.2f body lengths a minute)",
                  speed * 1e3, 100 * ratio, target * 1e3, r.speed_body_lengths_per_min);
  else
    std::snprintf(b, sizeof b, "does not walk: %.1f mm/s along the target path against its %.1f mm/s (%.0f%%)",
                  speed * 1e3, target * 1e3, 100 * ratio);
  v.headline = b;
  std::snprintf(b, sizeof b, "heading: turned %.0f deg (the target %.0f deg)", r.heading_change_deg, r.target_heading_change_deg);
  v.heading = b;
  if (v.evaluated) {
    v.tried = "tried: the controls as given (simulated, not optimized)";
  } else {
    const int iterations = r.iterations.empty() ? 0 : r.iterations.back().iteration;
    std::snprintf(b, sizeof b, "tried: %d Gauss-Newton iteration%s", iterations, iterations == 1 ? "" : "s");
    v.tried = b;
    if (!r.stop_reason.empty()) v.tried += " (" + r.stop_reason + ")";
    if (r.discovery_evaluations > 0) {
      std::snprintf(b, sizeof b, " after gait discovery: %d candidate controls, the best from %s", r.discovery_evaluations,
                    r.discovery_origin.empty() ? "?" : r.discovery_origin.c_str());
      v.tried += b;
    }
  }
  return v;
}

void Optimization::poll(Log& log) {
  auto s = job.snapshot();
  if (s->sequence <= forgotten_sequence) {
    if (!snapshot || snapshot->state != JobState::kIdle) snapshot = std::make_shared<OptimizationSnapshot>();
    return;
  }
  // an accepted co-design's snapshot names the design revision the acceptance made
  snapshot = adopted && adopted->sequence == s->sequence ? adopted : s;
  if (s->state == JobState::kFailed && s->sequence > logged_sequence) {
    log.add("optimization failed: " + s->message, true);
    logged_sequence = s->sequence;
  }
  // a finished (or cancelled) run's verdict, once
  if ((s->state == JobState::kFinished || s->state == JobState::kCancelled) && s->result && s->sequence > verdict_sequence) {
    verdict_sequence = s->sequence;
    const ResultRecord& r = *verdict_result();
    const RunVerdict v = run_verdict(r);
    std::string line = shown_is_loaded ? "result '" + r.gait_name + "' (" + loaded_path + "): "
                                       : "optimization of gait '" + r.gait_name + "' " +
                                             (s->state == JobState::kCancelled ? "cancelled" : "finished") + ": ";
    line += v.headline + "; " + v.heading + "; " + v.tried;
    if (!v.walks && !v.evaluated) line += ". " + v.verdict;
    log.add(line);
  }
}

void Optimization::forget() {
  job.cancel_and_wait();
  forgotten_sequence = job.snapshot()->sequence;
  snapshot = std::make_shared<OptimizationSnapshot>();
  shown_is_loaded = false;
  loaded.reset();
  loaded_path.clear();
  settling.reset();
  adopted.reset();
}

bool Optimization::design_pending(const Document& doc) const {
  return snapshot && snapshot->codesign && snapshot->found_spec && snapshot->result && !shown_is_loaded &&
         (snapshot->state == JobState::kFinished || snapshot->state == JobState::kCancelled) &&
         snapshot->design_revision == doc.revision() && snapshot->sequence > decided_sequence;
}

const std::vector<std::vector<Eigen::Vector3d>>* Optimization::candidate_cables(const Document& doc) const {
  if (!snapshot || !snapshot->codesign || snapshot->design_cables.empty() || shown_is_loaded) return nullptr;
  if (snapshot->design_revision != doc.revision() || snapshot->sequence <= decided_sequence) return nullptr;
  if (snapshot->state == JobState::kFailed) return nullptr;
  if (snapshot->finished() && !design_pending(doc)) return nullptr;
  return &snapshot->design_cables;
}

bool Optimization::accept_design(Document& doc, Log& log) {
  if (!design_pending(doc)) {
    log.add("no co-designed cables to accept: run Optimize with \"Optimize the cables too\" first", true);
    return false;
  }
  const RobotSpec& found = *snapshot->found_spec;
  const RobotSpec& now = doc.spec();
  // the run worked on a copy of this very revision: the same cables and motors, by name
  bool fits = found.cables.size() == now.cables.size() && found.motors.size() == now.motors.size();
  for (size_t c = 0; fits && c < now.cables.size(); ++c) fits = found.cables[c].name == now.cables[c].name;
  for (size_t m = 0; fits && m < now.motors.size(); ++m) fits = found.motors[m].name == now.motors[m].name;
  if (!fits) {
    log.add("the co-designed cables do not fit this design (its cables or motors differ): discard them", true);
    return false;
  }
  doc.edit(
      "Accept co-designed cables",
      [&](RobotSpec& s) {
        for (size_t c = 0; c < s.cables.size(); ++c) {
          s.cables[c].points = found.cables[c].points;
          s.cables[c].assembly_length = found.cables[c].assembly_length;
        }
        for (size_t m = 0; m < s.motors.size(); ++m) {
          s.motors[m].min_contraction = found.motors[m].min_contraction;
          s.motors[m].max_contraction = found.motors[m].max_contraction;
        }
      },
      0);
  decided_sequence = snapshot->sequence;
  // the motion was computed for the cables just accepted: it belongs to the new revision
  auto a = std::make_shared<OptimizationSnapshot>(*snapshot);
  a->design_revision = doc.revision();
  a->design_cables.clear();
  char m[160];
  std::snprintf(m, sizeof m, "%s; the cables it found are the design's now (points moved up to %.1f mm)",
                a->state == JobState::kCancelled ? "cancelled" : "done", a->max_point_displacement * 1e3);
  a->message = m;
  adopted = a;
  snapshot = adopted;
  char b[160];
  std::snprintf(b, sizeof b, "accepted the co-designed cables (points moved up to %.1f mm); Undo restores the old ones",
                a->max_point_displacement * 1e3);
  log.add(b);
  for (const std::string& n : a->design_notes) log.add(n);
  return true;
}

void Optimization::discard_design(const Document& doc, Log& log) {
  if (!design_pending(doc)) return;
  forget();
  log.add("discarded the co-designed cables; the design keeps its own");
}

void Optimization::show_settling(std::shared_ptr<const OptimizationSnapshot> motion) {
  settling = std::move(motion);
  settling_since = std::max(snapshot ? snapshot->sequence : 0, job.snapshot()->sequence);
}

const ResultRecord* Optimization::verdict_result() const {
  if (!snapshot || !snapshot->result) return nullptr;
  return shown_is_loaded && loaded ? loaded.get() : snapshot->result.get();
}

const ResultRecord* Optimization::result_for(const Document& doc) const {
  if (!snapshot || !snapshot->result || snapshot->design_revision != doc.revision()) return nullptr;
  if (snapshot->state != JobState::kFinished && snapshot->state != JobState::kCancelled) return nullptr;
  // a co-design's result is of the cables it found: the design's only once they are accepted
  if (snapshot->codesign && snapshot != adopted) return nullptr;
  return verdict_result();
}

bool Optimization::start(const Document& doc, const GaitSettings& gait, bool warm_start, Log& log) {
  if (job.busy()) {
    log.add("an optimization is already running: cancel it first", true);
    return false;
  }
  if (!doc.mesh()) {
    log.add("the design has no body yet: import and tetrahedralize a mesh first", true);
    return false;
  }
  OptimizationRequest req;
  req.spec = doc.spec();
  req.mesh = std::shared_ptr<const TetMesh>(doc.mesh(), &doc.mesh()->tets);
  req.gait = gait;
  req.design_revision = doc.revision();
  req.source = {doc.path(), robot_to_json(doc.spec())};
  // the editor's frames come first: at +10 the optimizer yields the cores while a frame
  // is made (p99 29 ms against 35 ms at +5, Puppy, two cores, bench/editor_frame_time.sh)
  // and takes them back between frames, which the editor draws only when needed
  req.nice_increment = 10;
  req.codesign = optimize_cables;
  if (optimize_cables && doc.spec().cables.empty()) {
    log.add("\"Optimize the cables too\" moves cable points, and the design has no cables: add a cable first", true);
    return false;
  }
  if (warm_start) {
    // the run's (or the opened result's) motion, even while the settling is shown
    const OptimizationSnapshot* s = shown_run();
    if (!s || !s->result) {
      log.add("no result to continue from: start an optimization first", true);
      return false;
    }
    if (s->design_revision != doc.revision()) {
      log.add("the result was computed for an earlier version of the design: start a new optimization", true);
      return false;
    }
    if (s->codesign && s != adopted.get()) {
      log.add("the result is of the co-designed cables: accept or discard them first", true);
      return false;
    }
    req.warm_keyframes = s->result->keyframes;
  }
  shown_is_loaded = false;
  loaded.reset();
  loaded_path.clear();
  if (auto st = job.start(std::move(req)); !st) {
    log.add(st.error().message, true);
    return false;
  }
  log.add(std::string(warm_start ? "continuing" : "started") + " optimizing gait '" + gait.name + "'" +
          (optimize_cables ? " and the cable points" : ""));
  return true;
}

bool Optimization::open_result(const std::string& path, const Document& doc, Log& log) {
  auto rec = load_result(path);
  if (!rec) {
    log.add("could not open result: " + rec.error().message, true);
    return false;
  }
  return open_record(std::make_shared<const ResultRecord>(std::move(*rec)), path, doc, log);
}

bool Optimization::open_record(std::shared_ptr<const ResultRecord> rec, const std::string& path, const Document& doc,
                               Log& log) {
  if (!doc.mesh()) {
    log.add("open the robot the result was computed for first (" + rec->robot_path + ")", true);
    return false;
  }
  if (static_cast<int>(rec->motor_names.size()) != static_cast<int>(doc.spec().motors.size())) {
    log.add(std::string("the result drives ") + std::to_string(rec->motor_names.size()) + " motors, this design has " +
                std::to_string(doc.spec().motors.size()) + ": open the robot it was computed for (" + rec->robot_path + ")",
            true);
    return false;
  }
  if (!rec->gait) {
    log.add("the result's gait settings cannot be read: empty", true);
    return false;
  }
  if (job.busy()) job.cancel_and_wait();
  OptimizationRequest req;
  req.spec = doc.spec();
  req.mesh = std::shared_ptr<const TetMesh>(doc.mesh(), &doc.mesh()->tets);
  req.gait = *rec->gait;
  req.gait.iterations = 0;  // simulate it, do not optimize
  req.warm_keyframes = rec->keyframes;
  req.design_revision = doc.revision();
  req.source = {doc.path(), robot_to_json(doc.spec())};
  if (auto st = job.start(std::move(req)); !st) {
    log.add(st.error().message, true);
    return false;
  }
  shown_is_loaded = true;
  loaded = std::move(rec);
  loaded_path = path;
  log.add("simulating result " + path);
  return true;
}

}  // namespace sinew::ui
