// The editor's services (ui/services.hpp).
#include "ui/services.hpp"

#include <cmath>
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

double ImportScale::metres_per_unit(const SurfaceMesh& raw) const {
  switch (mode) {
    case Mode::kUnits: return unit;
    case Mode::kFactor: return factor;
    case Mode::kFitLength: {
      const double f = fit_scale(raw, fit_length);
      return f > 0 ? f : 1.0;
    }
  }
  return 1.0;
}

TetrahedralizeOptions Meshing::default_tet_options() {
  TetrahedralizeOptions o;
  o.max_nodes = 700;  // the shipped robots have 434-626 nodes: a rollout in 2-3 s here
  return o;
}

void Meshing::start_import(const std::string& path, Log& log) {
  imported_path = path;
  ImportOptions opts;
  opts.up_axis = up_axis;  // the scale is applied afterwards, so it can change without reading the file again
  import_task.start("importing " + path, [path, opts](const std::atomic<bool>& cancel) {
    ImportOptions o = opts;
    o.cancel = &cancel;
    return import_surface(path, o);
  });
  log.add("importing " + path + " ...");
}

void Meshing::take_import(SurfaceMesh surface) {
  static std::uint64_t next_source = 0;
  raw = std::move(surface);
  raw_report = analyze_surface(*raw);
  source_id = ++next_source + (1ull << 32);  // apart from adopted bodies' ids
  adopted_from = nullptr;
  scale = import_scale;
  apply_scale();
}

void Meshing::adopt_body(const BodyMesh& body) {
  static std::uint64_t next_source = 0;
  // the boundary as a surface of its own (only the nodes it uses)
  std::vector<int> index(body.tets.nodes.rows(), -1);
  SurfaceMesh s;
  int n = 0;
  for (Eigen::Index f = 0; f < body.surface.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (index[body.surface(f, k)] < 0) index[body.surface(f, k)] = n++;
  s.vertices.resize(n, 3);
  for (Eigen::Index i = 0; i < body.tets.nodes.rows(); ++i)
    if (index[i] >= 0) s.vertices.row(index[i]) = body.tets.nodes.row(i);
  s.triangles.resize(body.surface.rows(), 3);
  for (Eigen::Index f = 0; f < body.surface.rows(); ++f)
    for (int k = 0; k < 3; ++k) s.triangles(f, k) = index[body.surface(f, k)];
  raw = std::move(s);
  raw_report = analyze_surface(*raw);
  imported_path.clear();
  source_id = ++next_source;
  adopted_from = &body;
  scale.mode = ImportScale::Mode::kFactor;
  scale.factor = 1.0;
  apply_scale();
  // the body is this surface as it is, only moved onto the ground: nothing to apply yet
  meshed_source_id = source_id;
  meshed_placement = placement;
}

void Meshing::apply_scale() {
  if (!raw) return;
  if (!imported_path.empty()) import_scale = scale;  // the next import starts from it
  placement = place_surface(*raw, scale.metres_per_unit(*raw), true);
  imported = placed(*raw, placement);
  // the report scales with the surface: no need to look for problems again
  imported_report = raw_report;
  const double s = placement.scale;
  imported_report.signed_volume = raw_report.signed_volume * s * s * s;
  imported_report.bbox_min = placement.apply(raw_report.bbox_min);
  imported_report.bbox_max = placement.apply(raw_report.bbox_max);
}

bool Meshing::scale_applied() const {
  return raw && meshed_source_id == source_id && std::abs(meshed_placement.scale - placement.scale) <= 1e-12 * placement.scale;
}

void Meshing::start_tetrahedralize(Log& log) {
  if (!imported) return;
  SurfaceMesh surface = *imported;
  const TetrahedralizeOptions opts = tet_options;
  mesh_task.start("tetrahedralizing", [surface, opts](const std::atomic<bool>& cancel) -> Result<MeshedBody> {
    TetrahedralizeOptions o = opts;
    o.cancel = &cancel;  // TetGen runs in a child process: cancel kills it at once
    MeshedBody out;
    auto tets = tetrahedralize(surface, o, &out.report);
    if (!tets) return tets.error();
    out.tets = std::move(*tets);
    // on the ground: simplifying the surface may have moved its lowest point a little
    if (out.tets.nodes.rows() > 0) out.tets.nodes.col(1).array() -= out.tets.nodes.col(1).minCoeff();
    return out;
  });
  log.add(opts.max_nodes > 0 ? "tetrahedralizing (at most " + std::to_string(opts.max_nodes) + " nodes) ..."
                             : std::string("tetrahedralizing ..."));
}

void Meshing::clear() {
  import_task.cancel();  // a late import or mesh of the previous design is dropped
  mesh_task.cancel();
  raw.reset();
  imported.reset();
  raw_report = imported_report = SurfaceReport{};
  imported_path.clear();
  source_id = meshed_source_id = 0;
  adopted_from = nullptr;
  last_report = TetrahedralizeReport{};
}

double estimated_rollout_seconds(int nodes, int steps) {
  return steps * 0.0157 * std::pow(std::max(nodes, 1) / 626.0, 1.5);
}

// ---------------------------------------------------------------- the design compiled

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

// ---------------------------------------------------------------- optimization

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

// ---------------------------------------------------------------- motors

Motors::Motors() = default;
Motors::~Motors() = default;

void Motors::stop() {
  if (session) session->request_stop();
}

}  // namespace sinew::ui
