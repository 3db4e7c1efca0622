// The optimization service (ui/services/optimization.hpp): the optimization job and the motion it shows.
#include "ui/services/optimization.hpp"

#include "io/result_io.hpp"

namespace sinew::ui {

void Optimization::poll(Log& log) {
  auto s = job.snapshot();
  if (s->sequence <= forgotten_sequence) {
    if (!snapshot || snapshot->state != JobState::kIdle) snapshot = std::make_shared<OptimizationSnapshot>();
    return;
  }
  snapshot = s;
  if (s->state == JobState::kFailed && s->sequence > logged_sequence) {
    log.add("optimization failed: " + s->message, true);
    logged_sequence = s->sequence;
  }
}

void Optimization::forget() {
  job.cancel_and_wait();
  forgotten_sequence = job.snapshot()->sequence;
  snapshot = std::make_shared<OptimizationSnapshot>();
  shown_is_loaded = false;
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
  if (warm_start) {
    const OptimizationSnapshot* s = shown();
    if (!s || !s->result) {
      log.add("no result to continue from: start an optimization first", true);
      return false;
    }
    if (s->design_revision != doc.revision()) {
      log.add("the result was computed for an earlier version of the design: start a new optimization", true);
      return false;
    }
    req.warm_keyframes = s->result->keyframes;
  }
  shown_is_loaded = false;
  if (auto st = job.start(std::move(req)); !st) {
    log.add(st.error().message, true);
    return false;
  }
  log.add(std::string(warm_start ? "continuing" : "started") + " optimizing gait '" + gait.name + "'");
  return true;
}

bool Optimization::open_result(const std::string& path, const Document& doc, Log& log) {
  auto rec = load_result(path);
  if (!rec) {
    log.add("could not open result: " + rec.error().message, true);
    return false;
  }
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
  log.add("simulating result " + path);
  return true;
}

}  // namespace sinew::ui
