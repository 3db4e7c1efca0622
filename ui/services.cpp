// The editor's services (ui/services.hpp).
#include "ui/services.hpp"

#include <cstdio>

#include "io/result_io.hpp"
#include "model/compile.hpp"
#include "motors/motor_session.hpp"

namespace sinew::ui {

void Log::add(const std::string& message, bool error) {
  status_ = message;
  status_error_ = error;
  lines_.emplace_back(message, error);
  if (lines_.size() > 500) lines_.pop_front();
  if (error) std::fprintf(stderr, "sinew: %s\n", message.c_str());
}

// ---------------------------------------------------------------- meshing

void Meshing::start_import(const std::string& path, Log& log) {
  imported_path = path;
  const ImportOptions opts = import_options;
  import_task.start("importing " + path, [path, opts](const std::atomic<bool>& cancel) {
    ImportOptions o = opts;
    o.cancel = &cancel;
    return import_surface(path, o);
  });
  log.add("importing " + path + " ...");
}

void Meshing::start_tetrahedralize(Log& log) {
  if (!imported) return;
  SurfaceMesh surface = *imported;
  const TetrahedralizeOptions opts = tet_options;
  mesh_task.start("tetrahedralizing", [surface, opts](const std::atomic<bool>& cancel) -> Result<TetMesh> {
    TetrahedralizeOptions o = opts;
    o.cancel = &cancel;  // TetGen runs in a child process: cancel kills it at once
    return tetrahedralize(surface, o);
  });
  log.add("tetrahedralizing ...");
}

// ---------------------------------------------------------------- the design compiled

void DesignCompiler::poll(const Document& doc) {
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

// ---------------------------------------------------------------- optimization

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

// ---------------------------------------------------------------- motors

Motors::Motors() = default;
Motors::~Motors() = default;

void Motors::stop() {
  if (session) session->request_stop();
}

}  // namespace sinew::ui
